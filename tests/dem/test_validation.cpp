// Invalid configurations are refused before a step; a run that blows up
// stops with a diagnosis.
#include "dem_test_support.hpp"

#include "dem/output.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

namespace dem = crushprob::dem;
using dem_test::cube;

namespace {

std::vector<dem::particle_spec> two_spheres() {
    std::vector<dem::particle_spec> p(2);
    p[0] = {0, 1e-3, -1.5e-3, 0, 0, 0, 0, 0, 0, 0, 0};
    p[1] = {1, 1e-3, 1.5e-3, 0, 0, 0, 0, 0, 0, 0, 0};
    return p;
}

dem::run_settings good_run() {
    dem::run_settings run;
    run.timestep = 1e-7;
    return run;
}

/// The message must name the parameter and show the offending value.
void expect_rejected(const std::vector<dem::particle_spec>& p, const dem::box_walls& w, const dem::contact_law& law,
                     const dem::run_settings& run, const std::string& parameter, const std::string& value) {
    try {
        dem::simulation sim(p, w, law, run);
        ADD_FAILURE() << "accepted a configuration with bad " << parameter;
    } catch (const dem::invalid_configuration& e) {
        const std::string message = e.what();
        EXPECT_NE(message.find(parameter), std::string::npos) << message;
        EXPECT_NE(message.find(value), std::string::npos) << message;
    }
}

}  // namespace

TEST(Validation, GoodConfigurationIsAccepted) {
    EXPECT_NO_THROW(dem::simulation(two_spheres(), cube(0.01), dem::contact_law{}, good_run()));
}

TEST(Validation, NonPositiveStiffness) {
    dem::contact_law law;
    law.ball_normal_stiffness = -4e6;
    expect_rejected(two_spheres(), cube(0.01), law, good_run(), "ball_normal_stiffness", "-4e+06");
    law = dem::contact_law{};
    law.wall_normal_stiffness = 0;
    expect_rejected(two_spheres(), cube(0.01), law, good_run(), "wall_normal_stiffness", "got 0");
    law = dem::contact_law{};
    law.ball_shear_stiffness = std::numeric_limits<double>::quiet_NaN();
    expect_rejected(two_spheres(), cube(0.01), law, good_run(), "ball_shear_stiffness", "nan");
}

TEST(Validation, NonPositiveDensity) {
    dem::contact_law law;
    law.density = 0;
    expect_rejected(two_spheres(), cube(0.01), law, good_run(), "density", "got 0");
}

TEST(Validation, DampingOutsideItsRangeAndWallFriction) {
    dem::contact_law law;
    law.local_damping = 1.0;
    expect_rejected(two_spheres(), cube(0.01), law, good_run(), "local_damping", "got 1");
    law = dem::contact_law{};
    law.wall_friction = 0.3;
    expect_rejected(two_spheres(), cube(0.01), law, good_run(), "wall_friction", "0.3");
}

TEST(Validation, SphereOutsideTheBox) {
    auto p = two_spheres();
    p[1].x = 0.0104;  // centre beyond the wall at 0.01
    expect_rejected(p, cube(0.01), dem::contact_law{}, good_run(), "particle 1 x", "0.0104");
    p = two_spheres();
    p[0].radius = -1e-3;
    expect_rejected(p, cube(0.01), dem::contact_law{}, good_run(), "particle 0 radius", "-0.001");
}

TEST(Validation, NaNPosition) {
    auto p = two_spheres();
    p[1].y = std::numeric_limits<double>::quiet_NaN();
    expect_rejected(p, cube(0.01), dem::contact_law{}, good_run(), "particle 1 y", "nan");
}

TEST(Validation, TimestepAboveTheStabilityLimit) {
    dem::run_settings run = good_run();
    run.timestep = 1e-6;  // limit for 1 mm spheres with Table 1 is about 4.2e-7 s
    expect_rejected(two_spheres(), cube(0.01), dem::contact_law{}, run, "timestep", "1e-06");
    run.timestep = 0;
    expect_rejected(two_spheres(), cube(0.01), dem::contact_law{}, run, "timestep", "got 0");
}

TEST(Validation, InvertedWallsAndDuplicateIds) {
    dem::box_walls w = cube(0.01);
    w.position[dem::y_max] = -0.02;
    expect_rejected(two_spheres(), w, dem::contact_law{}, good_run(), "wall position[3]", "-0.02");
    auto p = two_spheres();
    p[1].id = 0;
    expect_rejected(p, cube(0.01), dem::contact_law{}, good_run(), "particle id", "unique");
}

TEST(Divergence, UnstableTimestepStopsWithADiagnosis) {
    // Two spheres pressed together, integrated at ten times the stability
    // limit (only possible through the explicit test override): the
    // oscillation grows until the overlap check stops the run.
    auto p = two_spheres();
    p[0].x = -0.99e-3, p[1].x = 0.99e-3;
    dem::contact_law law = dem_test::undamped_law();
    dem::run_settings run;
    run.allow_unstable_timestep = true;
    dem::simulation probe(p, cube(0.01), law, good_run());
    run.timestep = 10 * probe.timestep_limit();
    dem::simulation sim(p, cube(0.01), law, run);
    try {
        sim.run(10000);
        ADD_FAILURE() << "the unstable run did not stop";
    } catch (const dem::simulation_diverged& e) {
        const std::string message = e.what();
        EXPECT_NE(message.find("diverged at step"), std::string::npos) << message;
        EXPECT_NE(message.find("stability limit"), std::string::npos) << message;
    }
    // Whatever was left in the state, the output guard never lets a NaN through.
    EXPECT_THROW(dem::finite_or_throw(std::numeric_limits<double>::quiet_NaN(), "x"), dem::simulation_diverged);
    EXPECT_EQ(dem::finite_or_throw(1.5, "x"), 1.5);
}
