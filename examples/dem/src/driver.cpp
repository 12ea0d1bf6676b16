// crushprob-dem: prepares a sample like the paper's, compresses it
// one-dimensionally and writes the tables the statistics are fitted to.

#include "dem/output.hpp"
#include "dem/preparation.hpp"
#include "dem/simulation.hpp"
#include "dem/strength_draw.hpp"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <numeric>
#include <string>
#include <vector>

namespace dem = crushprob::dem;

namespace {

struct options {
    std::size_t particles = 8943;
    std::uint64_t seed = 1;
    std::string crush = "none";
    double strain_max = 0.08;
    std::vector<double> snapshot_stresses;
    std::string out_dir = "dem-out";
    std::int64_t bench_steps = 0;
    int threads = 1;
    std::string vector_loops = "avx512";
    std::string prepared_file;
    std::string lammps_data;
    std::string save_final;
    std::int64_t series_every = 500;
    double shortening_rate = 0.1;  // m/s, both walls together
    std::string damping = "local";
    double gamma_n = 0, gamma_t = 0;
    double timestep_factor = dem::reference_timestep_factor;
    double crush_margin_diameters = 3;
    double prep_friction = 0.5;
    double prep_max_stress = 1e3;
    std::int64_t growth_steps = 20000, settle_steps = 40000;
    double porosity = 0.448;
    double width = 0.06;
};

dem::vector_isa vector_loops_of(const std::string& name) {
    if (name == "portable") return dem::vector_isa::portable;
    if (name == "avx2") return dem::vector_isa::avx2;
    if (name == "avx512") return dem::vector_isa::avx512;
    throw dem::invalid_configuration("crushprob-dem: parameter '--vector-loops' must be portable, avx2 or avx512, got '" +
                                     name + "'");
}

const char* name_of(dem::vector_isa isa) {
    return isa == dem::vector_isa::avx512 ? "avx512" : isa == dem::vector_isa::avx2 ? "avx2" : "portable";
}

std::unique_ptr<dem::simulation> make_sample(const options& o, const dem::contact_law& law) {
    dem::preparation_settings prep;
    prep.particles = o.particles;
    prep.seed = o.seed;
    prep.law = law;
    prep.threads = o.threads;
    prep.vector_loops = vector_loops_of(o.vector_loops);
    prep.timestep_factor = o.timestep_factor;
    prep.friction_during_growth = o.prep_friction;
    prep.max_prepared_stress = o.prep_max_stress;
    prep.growth_steps = o.growth_steps;
    prep.settle_steps_max = o.settle_steps;
    prep.target_porosity = o.porosity;
    prep.width = o.width;
    if (!o.prepared_file.empty() && std::filesystem::exists(o.prepared_file)) {
        dem::run_settings run;
        run.timestep = dem::reference_timestep(prep.radius_min, law, o.timestep_factor);
        run.threads = o.threads;
        run.vector_loops = prep.vector_loops;
        run.skin = prep.skin;
        auto sim = dem::load_state(o.prepared_file, law, run, &std::cerr);
        if (sim->size() != o.particles)
            throw dem::invalid_configuration("crushprob-dem: parameter '--prepared' holds " +
                                             std::to_string(sim->size()) + " particles, --particles is " +
                                             std::to_string(o.particles));
        std::cerr << "loaded prepared sample from " << o.prepared_file << '\n';
        return sim;
    }
    const auto start = std::chrono::steady_clock::now();
    auto sim = dem::prepare_sample(prep, &std::cerr);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::cerr << "prepared " << sim->size() << " spheres in " << seconds << " s (" << sim->steps_taken()
              << " steps)\n";
    if (!o.prepared_file.empty()) dem::save_state(*sim, o.prepared_file);
    return sim;
}

double mean_diameter(const dem::simulation& sim) {
    double sum = 0;
    for (std::size_t i = 0; i < sim.size(); ++i) sum += 2 * sim.radius(i);
    return sum / static_cast<double>(sim.size());
}

void describe(const dem::simulation& sim) {
    const auto lw = sim.love_weber_stress();
    std::cerr << "sample: " << sim.size() << " spheres, box "
              << (sim.walls().position[dem::x_max] - sim.walls().position[dem::x_min]) * 1e3 << " x "
              << (sim.walls().position[dem::y_max] - sim.walls().position[dem::y_min]) * 1e3 << " x "
              << (sim.walls().position[dem::z_max] - sim.walls().position[dem::z_min]) * 1e3 << " mm, porosity "
              << dem::porosity(sim) << ", coordination " << sim.coordination() << ", axial wall stress "
              << sim.wall_stress_axial() << " Pa, mean Love-Weber stress " << (lw[0] + lw[4] + lw[8]) / 3
              << " Pa, dt " << sim.timestep() << " s\n";
}

// The number of steps, at most `limit`, after which the axial strain first
// reaches `strain_max`: the walls advanced as the simulation advances them
// (position += dt * velocity a step), so that run(k) stops where stepping
// one step at a time would.
std::int64_t steps_before_strain(const dem::simulation& sim, double height0, double strain_max, std::int64_t limit) {
    dem::box_walls walls = sim.walls();
    for (std::int64_t k = 1; k < limit; ++k) {
        for (int w = 0; w < 6; ++w) walls.position[w] += sim.timestep() * walls.velocity[w];
        if (!((height0 - (walls.position[dem::z_max] - walls.position[dem::z_min])) / height0 < strain_max)) return k;
    }
    return limit;
}

int run(const options& o) {
    dem::contact_law law;
    if (o.damping == "viscous") {
        law.damping = dem::damping_mode::viscous;
        law.viscous_normal_rate = o.gamma_n;
        law.viscous_tangential_rate = o.gamma_t;
    } else if (o.damping != "local") {
        throw dem::invalid_configuration("crushprob-dem: parameter '--damping' must be local or viscous, got '" +
                                         o.damping + "'");
    }
    if (!(o.strain_max > 0 && o.strain_max < 0.5))
        throw dem::invalid_configuration("crushprob-dem: parameter '--strain-max' must lie in (0, 0.5), got " +
                                         std::to_string(o.strain_max));
    if (!(o.shortening_rate > 0))
        throw dem::invalid_configuration("crushprob-dem: parameter '--rate' must be positive, got " +
                                         std::to_string(o.shortening_rate));
    if (o.series_every < 1)
        throw dem::invalid_configuration("crushprob-dem: parameter '--series-every' must be at least 1, got " +
                                         std::to_string(o.series_every));
    // Parse the crush mode before the (long) preparation, so a typo fails at once.
    dem::strength_draw draw;
    if (o.crush.rfind("strength:", 0) == 0) {
        draw = dem::strength_from_scene_file(o.crush.substr(9));
    } else if (o.crush.rfind("stress:", 0) == 0) {
        double sigma = 0;
        try {
            sigma = std::stod(o.crush.substr(7));
        } catch (const std::exception&) {
            throw dem::invalid_configuration("crushprob-dem: parameter '--crush' stress must be a number in Pa, got '" +
                                             o.crush + "'");
        }
        draw = dem::characteristic_stress_strength(sigma);
    } else if (o.crush != "none") {
        throw dem::invalid_configuration(
            "crushprob-dem: parameter '--crush' must be none, strength:SCENE.json or stress:SIGMA, got '" + o.crush + "'");
    }

    auto sim_ptr = make_sample(o, law);
    dem::simulation& sim = *sim_ptr;
    describe(sim);
    if (!o.lammps_data.empty()) dem::write_lammps_data(sim, o.lammps_data);
    if (o.bench_steps > 0 && !o.lammps_data.empty()) {
        const auto& w = sim.walls().position;
        std::cout.precision(17);
        std::cout << "lammps: -var xhi " << w[dem::x_max] << " -var yhi " << w[dem::y_max] << " -var zlo " << w[dem::z_min]
                  << " -var zhi " << w[dem::z_max] << " -var dt " << sim.timestep() << '\n';
    }

    const double margin = o.crush_margin_diameters * mean_diameter(sim);
    std::vector<double> strengths(sim.size(), std::numeric_limits<double>::infinity());
    if (draw) {
        std::vector<double> radius_by_id(sim.size());
        for (std::size_t i = 0; i < sim.size(); ++i) radius_by_id.at(static_cast<std::size_t>(sim.id(i))) = sim.radius(i);
        strengths = dem::draw_strengths(draw, radius_by_id, o.seed);
    }
    sim.set_crushing(strengths, margin);
    sim.set_wall_velocity(dem::z_min, 0.5 * o.shortening_rate);
    sim.set_wall_velocity(dem::z_max, -0.5 * o.shortening_rate);

    if (o.bench_steps > 0) {
        const double coordination_before = sim.coordination();
        const std::int64_t builds_before = sim.neighbour_list_builds();
        const auto start = std::chrono::steady_clock::now();
        const std::clock_t cpu_start = std::clock();
        sim.run(o.bench_steps);
        const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        const double cpu_seconds = static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC;
        const double atom_steps = static_cast<double>(sim.size()) * static_cast<double>(o.bench_steps);
        const double rate = atom_steps / seconds;
        std::cout << "crushprob-dem bench: " << sim.size() << " atoms, " << o.bench_steps << " steps, " << o.threads
                  << " thread(s), vector loops " << name_of(sim.vector_loops()) << ", dt " << sim.timestep() << " s, coordination " << coordination_before << " -> "
                  << sim.coordination() << ", neighbour pairs " << sim.neighbour_pairs() << ", neighbour-list builds "
                  << sim.neighbour_list_builds() - builds_before << ", " << seconds
                  << " s wall, " << cpu_seconds << " s cpu, atom-steps/s " << rate << " (per cpu-second "
                  << atom_steps / cpu_seconds << ")\n";
        return 0;
    }

    std::filesystem::create_directories(o.out_dir);
    const std::string dir = o.out_dir + "/";
    std::ofstream series(dir + "series.csv");
    std::ofstream crushes(dir + "crushes.csv");
    if (!series || !crushes) throw std::runtime_error("crushprob-dem: cannot write into '" + o.out_dir + "'");
    series.precision(10);
    crushes.precision(10);
    series << "step,time_s,strain,stress_axial_Pa,stress_love_weber_Pa,F_mean_max_N,coordination,crushed,"
              "crushed_fraction_active,unbalanced_ratio\n";
    crushes << "step,strain,F_mean_max_N,id,radius_m,force_N,strength_N\n";
    if (draw) {
        // Every drawn strength, so that a reader can compare the draws with their
        // distribution (the paper's Fig. 3), not only the strengths of crushed grains.
        std::ofstream drawn(dir + "strengths.csv");
        if (!drawn) throw std::runtime_error("crushprob-dem: cannot write into '" + o.out_dir + "'");
        drawn.precision(17);
        drawn << "id,radius_m,strength_N\n";
        for (std::size_t i = 0; i < sim.size(); ++i)
            drawn << sim.id(i) << ',' << sim.radius(i) << ',' << strengths.at(static_cast<std::size_t>(sim.id(i))) << '\n';
    }

    const double height0 = sim.walls().position[dem::z_max] - sim.walls().position[dem::z_min];
    const std::int64_t step0 = sim.steps_taken();
    const double active0 = static_cast<double>(sim.active_count());
    auto strain_now = [&] {
        return (height0 - (sim.walls().position[dem::z_max] - sim.walls().position[dem::z_min])) / height0;
    };
    std::vector<double> snapshots = o.snapshot_stresses;
    std::sort(snapshots.begin(), snapshots.end());
    std::size_t next_snapshot = 0;
    std::size_t snapshot_number = 0;
    const auto start = std::chrono::steady_clock::now();
    auto last_report = start;
    const std::int64_t total_steps =
        static_cast<std::int64_t>(std::ceil(o.strain_max * height0 / (o.shortening_rate * sim.timestep())));

    auto write_row = [&] {
        const double stress = dem::finite_or_throw(sim.wall_stress_axial(), "wall stress");
        const auto lw = sim.love_weber_stress();
        series << sim.steps_taken() - step0 << ',' << (sim.steps_taken() - step0) * sim.timestep() << ','
               << strain_now() << ',' << stress << ',' << dem::finite_or_throw(lw[8], "Love-Weber stress") << ','
               << dem::finite_or_throw(sim.mean_max_force_active(), "F_mean_max") << ',' << sim.coordination() << ','
               << sim.crushed_count() << ',' << static_cast<double>(sim.crushed_count()) / active0 << ','
               << dem::finite_or_throw(sim.unbalanced_ratio(), "unbalanced ratio") << '\n';
        while (next_snapshot < snapshots.size() && stress >= snapshots[next_snapshot]) {
            ++snapshot_number;
            dem::write_particles_csv(sim, dir + "particles_" + std::to_string(snapshot_number) + ".csv");
            dem::write_contacts_csv(sim, dir + "contacts_" + std::to_string(snapshot_number) + ".csv");
            std::cerr << "snapshot " << snapshot_number << " at axial stress " << stress << " Pa (requested "
                      << snapshots[next_snapshot] << " Pa), strain " << strain_now() << '\n';
            ++next_snapshot;
        }
    };

    write_row();
    while (strain_now() < o.strain_max) {
        if (sim.crushing_enabled()) {
            sim.step();
        } else {
            // No crush events to write between rows: run to the next row (or
            // to the final strain) in one call, one OpenMP region.
            const std::int64_t to_row = o.series_every - (sim.steps_taken() - step0) % o.series_every;
            sim.run(steps_before_strain(sim, height0, o.strain_max, to_row));
        }
        for (const dem::crush_event& e : sim.take_crush_events())
            crushes << e.step - step0 << ',' << strain_now() << ',' << e.mean_max_force_active << ',' << e.id << ','
                    << e.radius << ',' << e.force << ',' << e.strength << '\n';
        if ((sim.steps_taken() - step0) % o.series_every == 0) write_row();
        const auto now = std::chrono::steady_clock::now();
        if (now - last_report > std::chrono::seconds(10)) {
            last_report = now;
            // So that a long run's tables can be watched while it runs.
            series.flush();
            crushes.flush();
            const double elapsed = std::chrono::duration<double>(now - start).count();
            const double done = static_cast<double>(sim.steps_taken() - step0);
            std::cerr << "compress: step " << sim.steps_taken() - step0 << "/" << total_steps << ", strain "
                      << strain_now() << ", stress " << sim.wall_stress_axial() << " Pa, crushed "
                      << sim.crushed_count() << ", max overlap/radius " << sim.max_overlap_ratio() << ", "
                      << done * static_cast<double>(sim.size()) / elapsed << " atom-steps/s, eta "
                      << elapsed / done * (static_cast<double>(total_steps) - done) << " s\n";
        }
    }
    write_row();
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::cerr << "compressed to strain " << strain_now() << " in " << seconds << " s ("
              << sim.steps_taken() - step0 << " steps), final axial stress " << sim.wall_stress_axial()
              << " Pa, crushed " << sim.crushed_count() << ", max overlap/radius " << sim.max_overlap_ratio() << '\n';
    if (!o.save_final.empty()) dem::save_state(sim, o.save_final);
    if (next_snapshot < snapshots.size())
        std::cerr << "note: " << snapshots.size() - next_snapshot << " requested snapshot stress(es) never reached\n";
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"crushprob-dem: one-dimensional compression of a sphere packing (Marketos & Bolton 2007)"};
    options o;
    app.add_option("--particles", o.particles, "number of spheres")->check(CLI::PositiveNumber);
    app.add_option("--seed", o.seed, "seed of the sample and of the strength draws");
    app.add_option("--crush", o.crush, "none | strength:SCENE.json | stress:SIGMA (Pa)");
    app.add_option("--strain-max", o.strain_max, "stop at this axial strain");
    app.add_option("--snapshots-at-stress", o.snapshot_stresses, "axial stresses [Pa] at which to write tables")
        ->delimiter(',');
    app.add_option("--out", o.out_dir, "output directory");
    app.add_option("--bench-steps", o.bench_steps, "run this many steps from the prepared state, print atom-steps/s");
    app.add_option("--threads", o.threads, "OpenMP threads");
    app.add_option("--vector-loops", o.vector_loops,
                   "widest vector loops to use if the CPU has them: avx512 | avx2 | portable (same results)");
    app.add_option("--prepared", o.prepared_file, "state file: loaded if it exists, else written after preparation");
    app.add_option("--save-final", o.save_final, "write the state reached at --strain-max (e.g. for --bench-steps)");
    app.add_option("--lammps-data", o.lammps_data, "write the prepared sample as a LAMMPS data file");
    app.add_option("--series-every", o.series_every, "steps between rows of series.csv");
    app.add_option("--rate", o.shortening_rate, "total shortening rate of the two z walls [m/s]");
    app.add_option("--damping", o.damping, "local (PFC, alpha 0.7) | viscous (LAMMPS gran/hooke/history)");
    app.add_option("--gamma-n", o.gamma_n, "viscous normal damping rate [1/s]");
    app.add_option("--gamma-t", o.gamma_t, "viscous tangential damping rate [1/s]");
    app.add_option("--timestep-factor", o.timestep_factor, "dt = factor sqrt(m_min / k_n)");
    app.add_option("--crush-margin-diameters", o.crush_margin_diameters,
                   "only particles farther than this many mean diameters from the z walls crush and count");
    app.add_option("--prep-friction", o.prep_friction, "ball friction while the radii grow");
    app.add_option("--prep-max-stress", o.prep_max_stress,
                   "grow again with 0.1 less friction while the prepared axial stress exceeds this [Pa]; inf keeps the first");
    app.add_option("--growth-steps", o.growth_steps, "steps of radius expansion");
    app.add_option("--settle-steps", o.settle_steps, "at most this many settling steps after growth");
    app.add_option("--porosity", o.porosity, "target porosity of the prepared sample");
    app.add_option("--width", o.width, "x and y side of the box [m]; the height follows from the porosity");
    CLI11_PARSE(app, argc, argv);
    try {
        return run(o);
    } catch (const std::exception& e) {
        std::cerr << e.what() << '\n';
        return 2;
    }
}
