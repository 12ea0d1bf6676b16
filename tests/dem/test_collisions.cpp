// Binary collisions against the closed-form linear spring(-dashpot) solution.
#include "dem_test_support.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace dem = crushprob::dem;
using dem_test::cube;

namespace {

constexpr double radius = 1.5e-3;
constexpr double pi = 3.14159265358979323846;

struct collision_outcome {
    double duration = 0;
    double restitution = 0;
    double worst_energy_error = 0;  // relative to the initial kinetic energy
};

/// Runs until the contact has opened again; returns duration, restitution
/// and the worst relative drift of kinetic + elastic energy.
collision_outcome collide(dem::simulation& sim, double approach_speed, bool against_wall) {
    collision_outcome out;
    const double e0 = sim.kinetic_energy();
    bool touched = false;
    std::int64_t contact_steps = 0;
    for (int n = 0; n < 2000000; ++n) {
        sim.step();
        const bool touching = !sim.contacts().empty();
        if (touching) ++contact_steps, touched = true;
        out.worst_energy_error =
            std::max(out.worst_energy_error, std::fabs(sim.kinetic_energy() + sim.elastic_energy() - e0) / e0);
        if (touched && !touching) break;
    }
    EXPECT_TRUE(touched);
    out.duration = static_cast<double>(contact_steps) * sim.timestep();
    const double separation_speed = against_wall ? sim.vz(0) : std::fabs(sim.vx(1) - sim.vx(0));
    out.restitution = separation_speed / approach_speed;
    return out;
}

/// Two spheres on the x axis 0.2 um apart, approaching each other at v each.
std::vector<dem::particle_spec> head_on_pair(double v) {
    std::vector<dem::particle_spec> p(2);
    p[0] = {0, radius, -radius - 1e-7, 0, 0, v, 0, 0, 0, 0, 0};
    p[1] = {1, radius, radius + 1e-7, 0, 0, -v, 0, 0, 0, 0, 0};
    return p;
}

dem::run_settings fine_steps(double mass, double stiffness) {
    dem::run_settings run;
    // 2e-4 of the natural time scale: the collision takes ~16000 steps, so
    // the integrator's O((omega dt)^2) energy error is far below 1e-6.
    run.timestep = 2e-4 * std::sqrt(mass / stiffness);
    return run;
}

}  // namespace

TEST(Collision, TwoSpheresHeadOnUndamped) {
    const dem::contact_law law = dem_test::undamped_law();
    const double m = dem::simulation::mass_of(radius, law.density);
    const double v = 0.1;
    dem::simulation sim(head_on_pair(v), cube(0.02), law, fine_steps(m, law.ball_normal_stiffness));
    const collision_outcome c = collide(sim, 2 * v, false);

    const double k_effective = law.ball_normal_stiffness / 2;  // two springs in series
    const double expected = pi * std::sqrt((m / 2) / k_effective);
    EXPECT_NEAR(c.duration, expected, 2 * sim.timestep() + 1e-4 * expected);
    EXPECT_NEAR(c.restitution, 1.0, 1e-6);
    EXPECT_LT(c.worst_energy_error, 1e-6);
    // Head-on with no spin: the shear spring never loads.
    EXPECT_EQ(sim.wx(0), 0.0);
}

TEST(Collision, SphereAgainstWallUndamped) {
    const dem::contact_law law = dem_test::undamped_law();
    const double m = dem::simulation::mass_of(radius, law.density);
    const double v = 0.1;
    const dem::box_walls walls = cube(0.02);
    std::vector<dem::particle_spec> p(1);
    p[0] = {0, radius, 0, 0, walls.position[dem::z_min] + radius + 1e-7, 0, 0, -v, 0, 0, 0};
    dem::simulation sim(p, walls, law, fine_steps(m, law.ball_normal_stiffness));
    const collision_outcome c = collide(sim, v, true);

    const double k_effective = law.ball_normal_stiffness * law.wall_normal_stiffness /
                               (law.ball_normal_stiffness + law.wall_normal_stiffness);
    const double expected = pi * std::sqrt(m / k_effective);
    EXPECT_NEAR(c.duration, expected, 2 * sim.timestep() + 1e-4 * expected);
    EXPECT_NEAR(c.restitution, 1.0, 1e-6);
    EXPECT_LT(c.worst_energy_error, 1e-6);
}

TEST(Collision, ViscousRestitutionMatchesTheDampedOscillator) {
    dem::contact_law law = dem_test::undamped_law();
    law.damping = dem::damping_mode::viscous;
    const double m = dem::simulation::mass_of(radius, law.density);
    const double k_effective = law.ball_normal_stiffness / 2;
    const double omega0 = std::sqrt(k_effective / (m / 2));
    law.viscous_normal_rate = 0.2 * omega0;
    const double omega_d = std::sqrt(omega0 * omega0 - 0.25 * law.viscous_normal_rate * law.viscous_normal_rate);
    const double v = 0.1;
    dem::simulation sim(head_on_pair(v), cube(0.02), law, fine_steps(m, law.ball_normal_stiffness));
    const collision_outcome c = collide(sim, 2 * v, false);
    EXPECT_NEAR(c.restitution, std::exp(-law.viscous_normal_rate * pi / (2 * omega_d)), 1e-4);
    EXPECT_NEAR(c.duration, pi / omega_d, 2 * sim.timestep() + 1e-4 * pi / omega_d);
}

TEST(Collision, LocalDampingRestitutionIsSqrtOfOneMinusOverOnePlusAlpha) {
    const dem::contact_law law;  // alpha = 0.7
    const double m = dem::simulation::mass_of(radius, law.density);
    dem::simulation sim(head_on_pair(0.1), cube(0.02), law, fine_steps(m, law.ball_normal_stiffness));
    const collision_outcome c = collide(sim, 0.2, false);
    // Loading against (1 + alpha) k, unloading against (1 - alpha) k: the
    // energy ratio of a linear contact is (1 - alpha) / (1 + alpha).
    EXPECT_NEAR(c.restitution, std::sqrt((1 - law.local_damping) / (1 + law.local_damping)), 1e-3);
}
