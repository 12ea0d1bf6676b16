// The contact law in isolation: the same inline function the kernel calls.
#include "dem/contact_law.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace dem = crushprob::dem;

TEST(ContactLaw, TableOneStiffnessesCombineInSeries) {
    const dem::effective_contact k{dem::contact_law{}};
    EXPECT_DOUBLE_EQ(k.ball_normal, 2e6);
    EXPECT_DOUBLE_EQ(k.ball_shear, 2e6);
    EXPECT_DOUBLE_EQ(k.wall_normal, 2e6);
    EXPECT_DOUBLE_EQ(k.ball_friction, 0.5);
    // Local damping mode carries no dashpots.
    EXPECT_EQ(k.viscous_normal_rate, 0.0);
}

TEST(ContactLaw, NormalForceIsLinearInOverlapAndPushesApart) {
    const dem::effective_contact k{dem::contact_law{}};
    double shear[3] = {0, 0, 0};
    const dem::contact_kinematics c{0, 0, 1, 1e-5, 0, 0, 0, 0, 1e-7};
    const dem::contact_force f = dem::ball_contact(k, c, shear);
    EXPECT_DOUBLE_EQ(f.normal, 2e6 * 1e-5);
    EXPECT_DOUBLE_EQ(f.fz, -20.0);  // on i, away from j (which lies along +z)
    EXPECT_EQ(f.fx, 0.0);
    EXPECT_EQ(f.cx, 0.0);
}

TEST(ContactLaw, SlidingStartsExactlyAtTheCoulombLimit) {
    const dem::effective_contact k{dem::contact_law{}};
    double shear[3] = {0, 0, 0};
    const double overlap = 2e-5, v = 1e-2, dt = 1e-7;
    const double normal = k.ball_normal * overlap;        // 40 N
    const double limit = k.ball_friction * normal;        // 20 N
    const double per_step = k.ball_shear * v * dt;         // 2e-3 N per step
    const int stick_steps = static_cast<int>(std::floor(limit / per_step));
    for (int n = 1; n <= stick_steps + 50; ++n) {
        const dem::contact_kinematics c{0, 0, 1, overlap, v, 0, 0, 0, dt};
        const dem::contact_force f = dem::ball_contact(k, c, shear);
        const double ft = std::hypot(f.fx, f.fy);
        if (n <= stick_steps) {
            EXPECT_NEAR(ft, n * per_step, 1e-9 * limit) << "still sticking at step " << n;
        } else {
            EXPECT_NEAR(ft, limit, 1e-12 * limit) << "sliding at step " << n;
            // The spring holds exactly the force on the cone, so reversal unloads from it.
            EXPECT_NEAR(k.ball_shear * shear[0], limit, 1e-9 * limit);
        }
        EXPECT_NEAR(f.fz, -normal, 1e-12 * normal);
    }
}

TEST(ContactLaw, ShearSpringTurnsWithTheContactKeepingItsLength) {
    const dem::effective_contact k{dem::contact_law{}};
    double shear[3] = {1e-6, 0, 0};
    const double angle = 0.1;  // the normal tilts from z towards x
    const dem::contact_kinematics c{std::sin(angle), 0, std::cos(angle), 1e-5, 0, 0, 0, 0, 1e-7};
    dem::ball_contact(k, c, shear);
    const double along_normal = shear[0] * std::sin(angle) + shear[2] * std::cos(angle);
    EXPECT_NEAR(along_normal, 0.0, 1e-20);
    EXPECT_NEAR(std::sqrt(shear[0] * shear[0] + shear[1] * shear[1] + shear[2] * shear[2]), 1e-6, 1e-18);
}

TEST(ContactLaw, ViscousModeDampsTheNormalApproach) {
    dem::contact_law law;
    law.damping = dem::damping_mode::viscous;
    law.viscous_normal_rate = 1000;
    const dem::effective_contact k{law};
    double shear[3] = {0, 0, 0};
    // j approaches i (relative velocity -0.1 m/s along n): the dashpot adds repulsion.
    const dem::contact_kinematics c{0, 0, 1, 1e-5, 0, 0, -0.1, 2e-5, 1e-7};
    const dem::contact_force f = dem::ball_contact(k, c, shear);
    EXPECT_DOUBLE_EQ(f.normal, 2e6 * 1e-5 + 2e-5 * 1000 * 0.1);
}
