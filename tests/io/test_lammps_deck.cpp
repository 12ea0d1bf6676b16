// Runs examples/lammps/in.compress with Debian's LAMMPS on 500 spheres,
// reads its dumps with the crushprob readers and checks them against the
// contact law, against each other and against the wall stress.
// Skipped (with the reason) when no `lmp` was found at configure time.
#include <crushprob/io/lammps.hpp>
#include <crushprob/io/reduce.hpp>
#include <crushprob/io/stress.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

using namespace crushprob::io;
namespace fs = std::filesystem;

namespace {

// Contact stiffness of the deck: PFC ball stiffness 4e6 N/m, two in series.
constexpr double contact_stiffness = 2e6;

struct stress_row {
    long step = -1;
    double strain = 0, zbot = 0, ztop = 0, lx = 0, ly = 0, sigma_bot = 0, sigma_top = 0;
};

std::vector<stress_row> read_stress(const std::string& path) {
    std::vector<stress_row> rows;
    std::ifstream in(path);
    std::string line;
    while (std::getline(in, line)) {
        if (line.empty() || line[0] == '#') continue;
        std::istringstream fields(line);
        stress_row r;
        fields >> r.step >> r.strain >> r.zbot >> r.ztop >> r.lx >> r.ly >> r.sigma_bot >> r.sigma_top;
        if (fields) rows.push_back(r);
    }
    return rows;
}

double sigma_walls_at(const stress_row& r) { return 0.5 * (r.sigma_top + r.sigma_bot); }

bool lmp_available(std::string& reason) {
    const std::string lmp = CRUSHPROB_LMP_EXECUTABLE;
    if (lmp.empty() || lmp.find("NOTFOUND") != std::string::npos) {
        reason = "no 'lmp' was found when the build was configured; install Debian's lammps "
                 "(apt-get install lammps) and reconfigure";
        return false;
    }
    if (!fs::exists(lmp)) {
        reason = "'" + lmp + "' (CMake cache variable CRUSHPROB_LMP) does not exist; "
                 "install Debian's lammps and reconfigure";
        return false;
    }
    return true;
}

}  // namespace

TEST(LammpsDeck, CompressionDumpsAgreeWithContactLawAndWallStress) {
    std::string reason;
    if (!lmp_available(reason)) GTEST_SKIP() << reason;

    const fs::path out = CRUSHPROB_DECK_WORK_DIR;  // in the build tree: one per build
    fs::remove_all(out);
    fs::create_directories(out);
    const std::string command = std::string("\"") + CRUSHPROB_LMP_EXECUTABLE + "\" -in \"" +
                                CRUSHPROB_LAMMPS_DECK + "\" -var outdir \"" + out.string() +
                                "\" -log \"" + (out / "log.lammps").string() + "\" -screen none";
    ASSERT_EQ(std::system(command.c_str()), 0) << command << "\nsee " << (out / "log.lammps");

    const auto stresses = read_stress((out / "stress.txt").string());
    ASSERT_GE(stresses.size(), 3u);

    lammps_atom_columns columns;
    columns.walls = {{"xwalls", -1}, {"ywalls", -2}, {"top", -3}, {"bot", -4}};
    lammps_atom_reader atoms((out / "atoms.dump").string(), columns);
    lammps_local_reader contacts((out / "contacts.dump").string());

    std::size_t snapshots = 0, jammed = 0, tail_checked = 0;
    while (atoms.next_snapshot()) {
        ASSERT_TRUE(contacts.next_snapshot());
        ASSERT_EQ(atoms.timestep(), contacts.timestep());
        const auto row = std::find_if(stresses.begin(), stresses.end(),
                                      [&](const stress_row& r) { return r.step == atoms.timestep(); });
        ASSERT_NE(row, stresses.end()) << "no stress line for step " << atoms.timestep();
        SCOPED_TRACE("timestep " + std::to_string(atoms.timestep()));
        ++snapshots;

        lammps_atom_snapshot snapshot = read_atom_snapshot(atoms);
        const particle_table& table = snapshot.particles;
        std::vector<contact_record> all = std::move(snapshot.wall_contacts);
        ASSERT_EQ(table.size(), 500u);
        for (const auto& q : table.particles()) {
            EXPECT_GE(q.radius, 0.001 - 1e-9);
            EXPECT_LE(q.radius, 0.002 + 1e-9);
        }
        EXPECT_NEAR(table.mean_radius(), 0.0015, 0.00006);  // 500 uniform draws: sd 0.013 mm

        // The wall stress the dump's wall contacts carry equals LAMMPS's own.
        const double area = row->lx * row->ly;
        double top_force = 0, bottom_force = 0;
        for (const auto& w : all) {
            if (w.j == -3) top_force += w.normal_force;
            if (w.j == -4) bottom_force += w.normal_force;
        }
        EXPECT_NEAR(top_force / area, row->sigma_top, 1e-6 * row->sigma_top);
        EXPECT_NEAR(bottom_force / area, row->sigma_bot, 1e-6 * row->sigma_bot);

        contact_record c;
        std::vector<contact_record> pairs;
        while (contacts.next(c)) pairs.push_back(c);
        double mean_normal = 0;
        for (const auto& k : pairs) mean_normal += k.normal_force / double(pairs.size());
        std::size_t pair_count = 0, off_law = 0;
        for (contact_record c : pairs) {
            attach_branch(c, table, contacts.box());
            // The pair/local force is the normal force and the ids of
            // property/local belong to it: F_n = k * overlap (+ a small dashpot).
            const auto& a = table.particles()[*table.find(c.i)];
            const auto& b = table.particles()[*table.find(c.j)];
            const double overlap = a.radius + b.radius - crushprob::io::detail::norm(*c.branch);
            // The dashpot adds m_eff gamma_n v_n (2.7 N per m/s): contacts
            // still ringing just past jamming are off by up to ~1.5 N, so the
            // law is asked to hold to 5 % of the force plus 5 % of the mean
            // force for 95 % of the contacts. A broken join of ids and forces
            // would be off by the force itself almost everywhere.
            if (std::abs(c.normal_force - contact_stiffness * overlap) >
                0.05 * std::abs(c.normal_force) + 0.05 * mean_normal)
                ++off_law;
            all.push_back(c);
            ++pair_count;
        }
        ASSERT_GT(pair_count, 0u);

        // Per-particle maxima: the accumulator against a plain map over the list.
        max_force_accumulator accumulator(table);
        std::map<particle_id, double> expected;
        for (const auto& k : all) {
            accumulator.add(k);
            expected[k.i] = std::max(expected[k.i], k.normal_force);
            if (!k.wall) expected[k.j] = std::max(expected[k.j], k.normal_force);
        }
        particle_forces forces = accumulator.result();
        for (const auto& s : forces.particles) {
            const auto it = expected.find(s.id);
            EXPECT_DOUBLE_EQ(s.max_normal_force, it == expected.end() ? 0.0 : it->second) << "id " << s.id;
        }

        // The sample starts loading at rest and unstressed, as the paper's
        // does: the stress checks need a jammed sample.
        if (sigma_walls_at(*row) < 1e5) continue;
        ++jammed;
        EXPECT_GT(pair_count, 500u);
        EXPECT_LE(off_law, pair_count / 20) << off_law << " of " << pair_count << " contacts off the contact law";

        // Love–Weber: the axial stress of the contacts (normal and tangential
        // forces) against the walls'. They differ by the particles' inertia
        // only: a few kPa while the sample jams, well under 1 % after.
        love_weber_stress sum;
        double lever = 0;  // sum of l_z^2/|l|: sigma_zz V = <N> * lever for a uniform N
        for (const auto& k : all) {
            sum.add(k);
            const double length = crushprob::io::detail::norm(*k.branch);
            lever += (*k.branch)[2] * (*k.branch)[2] / length;
        }
        const double volume = area * (row->ztop - row->zbot);
        const double sigma_walls = sigma_walls_at(*row);
        const double sigma_contacts = sum.stress(volume)[2][2];
        std::cout << "step " << atoms.timestep() << ": sigma_walls " << sigma_walls
                  << " Pa, Love-Weber " << sigma_contacts << " Pa, contacts " << pair_count
                  << ", off-law " << off_law << "\n";
        EXPECT_NEAR(sigma_contacts, sigma_walls, 0.01 * sigma_walls + 5e3);

        // F̄ against the mean normal force that would carry sigma_zz through
        // Love–Weber (sigma_zz V = <N> sum l_z^2/|l|). A particle's maximum
        // exceeds the mean of its contacts, rattlers count with F = 0 and
        // vertical contacts (heavier in <N>) carry more: the two stay within
        // a factor of two of each other.
        const active_region region = active_region::from_extent(table, 2);
        const std::size_t active = apply_active_region(forces, region);
        EXPECT_GT(active, 200u);
        const normalised_forces samples = normalise(forces);
        const double mean_normal_from_stress = sigma_walls * volume / lever;
        const double ratio = samples.mean_max_force / mean_normal_from_stress;
        std::cout << "  active " << active << ", F-bar " << samples.mean_max_force
                  << " N, <N> from stress " << mean_normal_from_stress << " N, ratio " << ratio << "\n";
        EXPECT_GT(ratio, 0.8);
        EXPECT_LT(ratio, 2.0);

        // Exponential-like tail: ln S(f) of the normalised maxima is close to
        // a straight line of negative slope above the mean. Checked once the
        // sample is well jammed (1 MPa); just past jamming the distribution
        // is broader, as force networks near jamming are.
        if (sigma_walls < 1e6) continue;
        ++tail_checked;
        std::vector<double> f = samples.f;
        std::sort(f.begin(), f.end());
        const double n = double(f.size());
        std::vector<double> xs, ys;
        for (std::size_t k = 0; k < f.size(); ++k) {
            const double survival = (n - double(k)) / n;
            if (f[k] >= 1.0 && survival >= 5.0 / n) {
                xs.push_back(f[k]);
                ys.push_back(std::log(survival));
            }
        }
        ASSERT_GE(xs.size(), 20u);
        double mx = 0, my = 0;
        for (std::size_t k = 0; k < xs.size(); ++k) { mx += xs[k]; my += ys[k]; }
        mx /= double(xs.size());
        my /= double(xs.size());
        double sxx = 0, sxy = 0, syy = 0;
        for (std::size_t k = 0; k < xs.size(); ++k) {
            sxx += (xs[k] - mx) * (xs[k] - mx);
            sxy += (xs[k] - mx) * (ys[k] - my);
            syy += (ys[k] - my) * (ys[k] - my);
        }
        const double slope = sxy / sxx, r2 = sxy * sxy / (sxx * syy);
        const double above_two = double(std::count_if(f.begin(), f.end(), [](double v) { return v > 2.0; })) / n;
        std::cout << "  tail: slope " << slope << ", R^2 " << r2 << ", S(2) " << above_two
                  << ", max f " << f.back() << "\n";
        EXPECT_LT(slope, -1.0);
        EXPECT_GT(slope, -10.0);
        EXPECT_GT(r2, 0.9);
        EXPECT_LT(above_two, 0.15);
    }
    EXPECT_FALSE(contacts.next_snapshot());
    EXPECT_GE(snapshots, 4u);
    EXPECT_GE(jammed, 3u);
    EXPECT_GE(tail_checked, 2u);
}
