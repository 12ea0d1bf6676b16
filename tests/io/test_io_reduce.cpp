// The reduction and the active-region filter on a hand-built sample whose
// maxima, region and mean are worked out in the comments.
#include "io_test_support.hpp"

#include <crushprob/io/csv.hpp>
#include <crushprob/io/reduce.hpp>
#include <crushprob/io/stress.hpp>

#include <gtest/gtest.h>

#include <cmath>

using namespace crushprob::io;

namespace {

particle_record make(particle_id id, double radius, double z) {
    particle_record p;
    p.id = id;
    p.radius = radius;
    p.position = {0.01, 0.01, z};
    return p;
}

// Walls at z = 0 and z = 30 mm (ids 1 and 4 touch them); mean radius
// (1 + 2 + 1.5 + 1 + 1.5)/5 = 1.4 mm, so 3 mean diameters = 8.4 mm.
particle_table sample() {
    particle_table table;
    table.add(make(1, 0.0010, 0.001));
    table.add(make(2, 0.0020, 0.012));
    table.add(make(3, 0.0015, 0.015));
    table.add(make(4, 0.0010, 0.029));
    table.add(make(5, 0.0015, 0.020));
    return table;
}

const char* const sample_contacts =
    "i,j,normal_force_N,wall\n"
    "1,2,5.0,0\n"
    "2,3,9.0,0\n"
    "3,5,3.0,0\n"
    "5,4,11.0,0\n"
    "1,2,7.0,1\n"  // particle 1 on wall 2: j is a wall id here, not particle 2
    "2,5,4.0,0\n";

}  // namespace

TEST(Reduce, TakesTheMaximumOverBothEndsAndWallContacts) {
    const particle_table table = sample();
    contact_csv_reader reader(io_test::write_temp("sample.csv", sample_contacts));
    const particle_forces forces = reduce_max_forces(reader, table);
    ASSERT_EQ(forces.particles.size(), 5u);
    // 1: max(5, wall 7); 2: max(5, 9, 4); 3: max(9, 3); 4: 11; 5: max(3, 11, 4)
    const double expected[5] = {7, 9, 9, 11, 11};
    const std::size_t contacts[5] = {2, 3, 2, 1, 3};
    for (std::size_t k = 0; k < 5; ++k) {
        EXPECT_DOUBLE_EQ(forces.particles[k].max_normal_force, expected[k]) << "particle " << k + 1;
        EXPECT_EQ(forces.particles[k].contacts, contacts[k]) << "particle " << k + 1;
    }
    EXPECT_EQ(forces.particle_contacts, 5u);
    EXPECT_EQ(forces.wall_contacts, 1u);
}

TEST(Reduce, ActiveRegionFromTheExtentKeepsOnlyTheInterior) {
    const particle_table table = sample();
    const active_region region = active_region::from_extent(table, 2);
    EXPECT_NEAR(region.lower_wall, 0.0, 1e-15);
    EXPECT_NEAR(region.upper_wall, 0.030, 1e-15);
    EXPECT_NEAR(region.margin, 0.0084, 1e-15);
    contact_csv_reader reader(io_test::write_temp("sample.csv", sample_contacts));
    particle_forces forces = reduce_max_forces(reader, table);
    // centres 1, 12, 15, 29, 20 mm: inside (8.4, 21.6) mm are 2, 3 and 5
    EXPECT_EQ(apply_active_region(forces, region), 3u);
    EXPECT_FALSE(forces.particles[0].active);
    EXPECT_TRUE(forces.particles[1].active);
    EXPECT_FALSE(forces.particles[3].active);
    // F̄ = (9 + 9 + 11)/3
    EXPECT_DOUBLE_EQ(mean_max_force(forces), 29.0 / 3.0);
    const normalised_forces n = normalise(forces);
    ASSERT_EQ(n.f.size(), 3u);
    EXPECT_DOUBLE_EQ(n.f[0], 27.0 / 29.0);
    EXPECT_DOUBLE_EQ(n.f[2], 33.0 / 29.0);
    EXPECT_DOUBLE_EQ(n.radius[1], 0.0015);
    EXPECT_EQ(n.id[2], 5);
}

TEST(Reduce, AWiderMarginAlongAnotherAxisAndRattlers) {
    particle_table table;
    table.add(make(10, 0.001, 0.010));
    table.add(make(11, 0.001, 0.012));
    table.add(make(12, 0.001, 0.014));  // no contact: a rattler, F = 0
    max_force_accumulator accumulator(table);
    contact_record c;
    c.i = 10;
    c.j = 11;
    c.normal_force = 6.0;
    accumulator.add(c);
    particle_forces forces = accumulator.result();
    // every centre is at x = 10 mm; walls at 0 and 20 mm with a 9 mm margin keep all
    EXPECT_EQ(apply_active_region(forces, active_region(0, 0.0, 0.020, 0.009)), 3u);
    EXPECT_DOUBLE_EQ(mean_max_force(forces), 4.0);  // (6 + 6 + 0)/3
    // a 10 mm margin leaves nobody: the mean is refused, not returned as NaN
    EXPECT_EQ(apply_active_region(forces, active_region(0, 0.0, 0.020, 0.010)), 0u);
    EXPECT_THROW(mean_max_force(forces), crushprob::invalid_parameter);
    EXPECT_THROW(active_region(3, 0.0, 1.0, 0.1), crushprob::invalid_parameter);
    EXPECT_THROW(active_region(2, 1.0, 0.0, 0.1), crushprob::invalid_parameter);
    EXPECT_THROW(active_region(2, 0.0, 1.0, -0.1), crushprob::invalid_parameter);
}

TEST(Reduce, TableLookupWorksForSparseIds) {
    particle_table table;
    table.add(make(5, 0.001, 0.0));
    table.add(make(1000000000000, 0.001, 0.0));
    EXPECT_EQ(table.find(1000000000000).value(), 1u);
    EXPECT_EQ(table.find(5).value(), 0u);
    EXPECT_FALSE(table.find(6).has_value());
    EXPECT_THROW(table.add(make(5, 0.001, 0.0)), crushprob::invalid_parameter);
}

TEST(Stress, LoveWeberSumsTheNormalPartOverBranchVectors) {
    particle_table table;
    table.add(make(1, 0.001, 0.001));
    table.add(make(2, 0.001, 0.003));
    contact_record c;
    c.i = 1;
    c.j = 2;
    c.normal_force = 10.0;
    attach_branch(c, table, box_bounds{});
    love_weber_stress sum;
    sum.add(c);  // l = (0, 0, 2 mm): σ_zz V = 10 N * 2 mm
    contact_record w;
    w.i = 1;
    w.j = -1;
    w.wall = true;
    w.normal_force = 4.0;
    w.branch = vector3{0.0, 0.0, -0.001};  // σ_zz V += 4 N * 1 mm
    sum.add(w);
    const auto s = sum.stress(1e-6);
    EXPECT_NEAR(s[2][2], (10.0 * 0.002 + 4.0 * 0.001) / 1e-6, 1e-9);
    EXPECT_NEAR(s[0][0], 0.0, 1e-12);
    EXPECT_NEAR(sum.branch_length_sum(), 0.003, 1e-15);
}

TEST(Stress, TheTangentialForceOnIEntersWithTheOppositeSign) {
    // l = (0, 0, 2 mm) from i to j; tangential force on i (1, 0, 0) N, so
    // i pushes j with (-1, 0, 0) N: sigma_xz V = -1 N * 2 mm, sigma_zz V = N * 2 mm
    contact_record c;
    c.normal_force = 10.0;
    c.branch = vector3{0.0, 0.0, 0.002};
    c.tangential_on_i = vector3{1.0, 0.0, 0.0};
    love_weber_stress sum;
    sum.add(c);
    EXPECT_NEAR(sum.moment()[0][2], -0.002, 1e-15);
    EXPECT_NEAR(sum.moment()[2][0], 0.0, 1e-15);
    EXPECT_NEAR(sum.moment()[2][2], 0.02, 1e-15);
    EXPECT_THROW(sum.stress(0.0), crushprob::invalid_parameter);
}
