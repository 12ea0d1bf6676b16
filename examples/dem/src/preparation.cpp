#include "dem/preparation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <ostream>
#include <random>
#include <sstream>
#include <string>

namespace crushprob::dem {

namespace {

constexpr double pi = 3.14159265358979323846;

// Portable uniform draw in [0, 1): the top 53 bits of the 64-bit engine, so
// a seed gives the same sample with any standard library.
double uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

[[noreturn]] void reject(const std::string& parameter, const std::string& requirement, double value) {
    std::ostringstream out;
    out.precision(17);
    out << "crushprob-dem: parameter '" << parameter << "' " << requirement << ", got " << value;
    throw invalid_configuration(out.str());
}

void validate(const preparation_settings& s) {
    if (s.particles < 1) reject("particles", "must be at least 1", static_cast<double>(s.particles));
    if (!(s.radius_min > 0) || !std::isfinite(s.radius_min)) reject("radius_min", "must be positive", s.radius_min);
    if (!(s.radius_max >= s.radius_min) || !std::isfinite(s.radius_max))
        reject("radius_max", "must be finite and at least radius_min", s.radius_max);
    if (!(s.width > 4 * s.radius_max) || !std::isfinite(s.width))
        reject("width", "must exceed four maximum radii", s.width);
    if (!(s.target_porosity > 0.25 && s.target_porosity < 0.95))
        reject("target_porosity", "must lie in (0.25, 0.95)", s.target_porosity);
    if (!(s.initial_radius_fraction > 0.3 && s.initial_radius_fraction <= 1))
        reject("initial_radius_fraction", "must lie in (0.3, 1]", s.initial_radius_fraction);
    if (!(s.friction_during_growth >= 0) || !std::isfinite(s.friction_during_growth))
        reject("friction_during_growth", "must be non-negative", s.friction_during_growth);
    if (s.growth_steps < 1) reject("growth_steps", "must be at least 1", static_cast<double>(s.growth_steps));
    if (s.settle_steps_max < 0)
        reject("settle_steps_max", "must be non-negative", static_cast<double>(s.settle_steps_max));
    if (!(s.timestep_factor > 0)) reject("timestep_factor", "must be positive", s.timestep_factor);
    if (!(s.max_prepared_stress > 0)) reject("max_prepared_stress", "must be positive (or infinite)", s.max_prepared_stress);
    if (!(s.friction_step > 0) || !std::isfinite(s.friction_step))
        reject("friction_step", "must be positive and finite", s.friction_step);
}

}  // namespace

double reference_timestep(double radius_min, const contact_law& law, double factor) {
    const double m_min = simulation::mass_of(radius_min, law.density);
    return factor * std::sqrt(m_min / std::max(law.ball_normal_stiffness, law.ball_shear_stiffness));
}

double porosity(const simulation& sim) {
    double solid = 0;
    for (std::size_t i = 0; i < sim.size(); ++i) solid += 4.0 / 3.0 * pi * std::pow(sim.radius(i), 3);
    return 1.0 - solid / sim.box_volume();
}

namespace {

/// One radius expansion at the given ball friction.
std::unique_ptr<simulation> grow_and_settle(const preparation_settings& s, double friction, std::ostream* progress) {
    std::mt19937_64 rng(s.seed);
    std::vector<double> radius(s.particles);
    double solid = 0;
    for (double& r : radius) {
        r = s.radius_min + (s.radius_max - s.radius_min) * uniform01(rng);
        solid += 4.0 / 3.0 * pi * r * r * r;
    }
    const double height = solid / ((1 - s.target_porosity) * s.width * s.width);
    if (!(height > 4 * s.radius_max)) reject("particles", "are too few to fill a box of this width", height);

    box_walls walls;
    walls.position = {0, s.width, 0, s.width, 0, height};

    // Random sequential placement at reduced radii on a hash grid.
    const double shrink = s.initial_radius_fraction;
    const double cell = 2 * s.radius_max * shrink;
    const int nx = std::max(1, static_cast<int>(s.width / cell));
    const int nz = std::max(1, static_cast<int>(height / cell));
    std::vector<std::vector<std::uint32_t>> grid(static_cast<std::size_t>(nx) * nx * nz);
    auto cell_of = [&](double c, double length, int n) {
        return std::min(n - 1, std::max(0, static_cast<int>(c / length * n)));
    };
    std::vector<std::uint32_t> order(s.particles);
    std::iota(order.begin(), order.end(), 0u);
    // Large spheres first: they are the hardest to fit.
    std::stable_sort(order.begin(), order.end(),
                     [&](std::uint32_t a, std::uint32_t b) { return radius[a] > radius[b]; });
    std::vector<particle_spec> specs(s.particles);
    constexpr int max_attempts = 100000;
    for (std::uint32_t k : order) {
        const double r = radius[k] * shrink;
        bool placed = false;
        for (int attempt = 0; attempt < max_attempts && !placed; ++attempt) {
            const double px = r + (s.width - 2 * r) * uniform01(rng);
            const double py = r + (s.width - 2 * r) * uniform01(rng);
            const double pz = r + (height - 2 * r) * uniform01(rng);
            const int cx = cell_of(px, s.width, nx), cy = cell_of(py, s.width, nx), cz = cell_of(pz, height, nz);
            bool free = true;
            for (int dz = -1; dz <= 1 && free; ++dz)
                for (int dy = -1; dy <= 1 && free; ++dy)
                    for (int dx = -1; dx <= 1 && free; ++dx) {
                        const int x = cx + dx, y = cy + dy, z = cz + dz;
                        if (x < 0 || y < 0 || z < 0 || x >= nx || y >= nx || z >= nz) continue;
                        for (std::uint32_t o : grid[(static_cast<std::size_t>(z) * nx + y) * nx + x]) {
                            const particle_spec& q = specs[o];
                            const double ddx = q.x - px, ddy = q.y - py, ddz = q.z - pz;
                            const double reach = q.radius + r;
                            if (ddx * ddx + ddy * ddy + ddz * ddz < reach * reach) {
                                free = false;
                                break;
                            }
                        }
                    }
            if (!free) continue;
            specs[k] = {static_cast<std::int64_t>(k), r, px, py, pz, 0, 0, 0, 0, 0, 0};
            grid[(static_cast<std::size_t>(cz) * nx + cy) * nx + cx].push_back(k);
            placed = true;
        }
        if (!placed) reject("initial_radius_fraction", "leaves no room for random placement", shrink);
    }

    run_settings run;
    run.timestep = reference_timestep(s.radius_min, s.law, s.timestep_factor);
    run.skin = s.skin;
    run.threads = s.threads;
    run.vector_loops = s.vector_loops;
    contact_law growth_law = s.law;
    growth_law.ball_friction = friction;
    growth_law.wall_friction = 0.0;
    auto sim = std::make_unique<simulation>(specs, walls, growth_law, run);

    using clock = std::chrono::steady_clock;
    auto last_report = clock::now();
    auto report = [&](const char* phase, std::int64_t done, std::int64_t total) {
        if (!progress || clock::now() - last_report < std::chrono::seconds(5)) return;
        last_report = clock::now();
        *progress << "prepare: " << phase << " step " << done << "/" << total << ", coordination "
                  << sim->coordination() << std::endl;
    };
    for (std::int64_t k = 1; k <= s.growth_steps; ++k) {
        const double fraction = static_cast<double>(k) / static_cast<double>(s.growth_steps);
        sim->set_radius_scale((shrink + (1 - shrink) * fraction) / shrink);
        sim->step();
        report("growth", k, s.growth_steps);
    }
    constexpr std::int64_t check_every = 500;
    for (std::int64_t k = 0; k < s.settle_steps_max; k += check_every) {
        if (sim->unbalanced_ratio() < s.settle_unbalanced_ratio) break;
        sim->run(check_every);
        report("settle", k, s.settle_steps_max);
    }
    contact_law final_law = s.law;
    sim->set_contact_law(final_law);
    sim->zero_velocities();
    return sim;
}

}  // namespace

std::unique_ptr<simulation> prepare_sample(const preparation_settings& s, std::ostream* progress) {
    validate(s);
    for (int attempt = 0;; ++attempt) {
        double friction = s.friction_during_growth - attempt * s.friction_step;
        if (friction < 1e-9 * s.friction_step) friction = 0;
        auto sim = grow_and_settle(s, friction, progress);
        const double stress = sim->wall_stress_axial();
        if (progress)
            *progress << "prepare: growth friction " << friction << ": porosity " << porosity(*sim)
                      << ", coordination " << sim->coordination() << ", axial wall stress " << stress << " Pa"
                      << std::endl;
        if (stress <= s.max_prepared_stress) return sim;
        if (friction == 0)
            reject("target_porosity",
                   "is not reached below max_prepared_stress = " + std::to_string(s.max_prepared_stress) +
                       " Pa even by frictionless growth (axial stress " + std::to_string(stress) +
                       " Pa; a box this small is dominated by its walls: more particles, or an infinite "
                       "max_prepared_stress to keep the jammed packing)",
                   s.target_porosity);
        // Jammed before full size: with less friction the packing densifies
        // further before it jams (a small, wall-dominated box needs this).
    }
}

}  // namespace crushprob::dem
