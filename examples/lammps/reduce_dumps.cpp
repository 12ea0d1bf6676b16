// crushprob_lammps_reduce: the per-snapshot statistics of a LAMMPS run of
// in.compress (or any run dumping the same columns), through crushprob::io.
//
//   crushprob_lammps_reduce ATOMS_DUMP CONTACTS_DUMP [--margin D] [--walls ID...] [--samples PREFIX]
//
// For every snapshot prints the timestep, the particle and contact counts,
// the number of active particles (centres more than D mean diameters, default
// 3, from the lowest and highest sphere surface along z), F̄ [N] and the
// Love–Weber sigma_zz [Pa] over the volume spanned by the spheres. With
// --samples, writes PREFIX<step>.csv with id,radius_m,f of the active
// particles, f = F/F̄, ready for the fits. The wall fixes default to the
// deck's: xwalls ywalls top bot.
#include <crushprob/io/lammps.hpp>
#include <crushprob/io/reduce.hpp>
#include <crushprob/io/stress.hpp>

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <vector>

namespace {

struct options {
    std::string atoms, contacts, samples_prefix;
    double margin_diameters = 3.0;
    std::vector<std::string> walls{"xwalls", "ywalls", "top", "bot"};
};

[[noreturn]] void usage() {
    std::fprintf(stderr, "usage: crushprob_lammps_reduce ATOMS_DUMP CONTACTS_DUMP [--margin D] "
                         "[--walls ID...] [--samples PREFIX]\n");
    std::exit(2);
}

options parse(int argc, char** argv) {
    options o;
    std::vector<std::string> positional;
    for (int k = 1; k < argc; ++k) {
        const std::string a = argv[k];
        if (a == "--margin" && k + 1 < argc) {
            o.margin_diameters = std::strtod(argv[++k], nullptr);
        } else if (a == "--samples" && k + 1 < argc) {
            o.samples_prefix = argv[++k];
        } else if (a == "--walls") {
            o.walls.clear();
            while (k + 1 < argc && argv[k + 1][0] != '-') o.walls.emplace_back(argv[++k]);
        } else if (!a.empty() && a[0] == '-') {
            usage();
        } else {
            positional.push_back(a);
        }
    }
    if (positional.size() != 2) usage();
    o.atoms = positional[0];
    o.contacts = positional[1];
    return o;
}

}  // namespace

int main(int argc, char** argv) {
    using namespace crushprob::io;
    const options o = parse(argc, argv);
    try {
        lammps_atom_columns columns;
        for (std::size_t w = 0; w < o.walls.size(); ++w)
            columns.walls.push_back({o.walls[w], -1 - particle_id(w)});
        lammps_atom_reader atoms(o.atoms, columns);
        lammps_local_reader contacts(o.contacts);
        std::printf("# step particles contacts wall_contacts active mean_max_force_N sigma_zz_Pa\n");
        while (atoms.next_snapshot()) {
            if (!contacts.next_snapshot() || contacts.timestep() != atoms.timestep()) {
                std::fprintf(stderr, "crushprob_lammps_reduce: %s has no snapshot for step %lld\n",
                             o.contacts.c_str(), static_cast<long long>(atoms.timestep()));
                return 1;
            }
            const lammps_atom_snapshot snapshot = read_atom_snapshot(atoms);
            const particle_table& table = snapshot.particles;
            max_force_accumulator maxima(table);
            love_weber_stress stress;
            contact_record c;
            while (contacts.next(c)) {
                attach_branch(c, table, contacts.box());
                stress.add(c);
                maxima.add(c);
            }
            for (const auto& w : snapshot.wall_contacts) {
                maxima.add(w);
                stress.add(w);
            }
            particle_forces forces = maxima.result();
            const active_region region = active_region::from_extent(table, 2, o.margin_diameters);
            const std::size_t active = apply_active_region(forces, region);
            const normalised_forces sample = normalise(forces);
            const box_bounds& box = atoms.box();
            const double volume = (box.upper[0] - box.lower[0]) * (box.upper[1] - box.lower[1]) *
                                  (region.upper_wall - region.lower_wall);
            std::printf("%lld %zu %zu %zu %zu %.10g %.10g\n", static_cast<long long>(atoms.timestep()),
                        table.size(), forces.particle_contacts, forces.wall_contacts, active,
                        sample.mean_max_force, stress.stress(volume)[2][2]);
            if (!o.samples_prefix.empty()) {
                const std::string path = o.samples_prefix + std::to_string(atoms.timestep()) + ".csv";
                std::FILE* out = std::fopen(path.c_str(), "w");
                if (!out) {
                    std::fprintf(stderr, "crushprob_lammps_reduce: cannot write %s\n", path.c_str());
                    return 1;
                }
                std::fprintf(out, "id,radius_m,f\n");
                for (std::size_t k = 0; k < sample.f.size(); ++k)
                    std::fprintf(out, "%lld,%.10g,%.10g\n", static_cast<long long>(sample.id[k]),
                                 sample.radius[k], sample.f[k]);
                std::fclose(out);
            }
        }
    } catch (const std::exception& e) {
        std::fprintf(stderr, "crushprob_lammps_reduce: %s\n", e.what());
        return 1;
    }
    return 0;
}
