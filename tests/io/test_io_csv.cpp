// The CSV readers on the committed fixtures: values worked out from the
// fixture text by hand.
#include "io_test_support.hpp"

#include <crushprob/io/csv.hpp>
#include <crushprob/io/reduce.hpp>

#include <gtest/gtest.h>

#include <vector>

using namespace crushprob::io;

TEST(ContactCsv, ReadsTheKernelLayoutWithEveryOptionalColumn) {
    contact_csv_reader reader(io_test::fixture("contacts_kernel.csv"));
    EXPECT_TRUE(reader.has_branch());
    EXPECT_TRUE(reader.has_wall_flag());
    std::vector<contact_record> all;
    contact_record c;
    while (reader.next(c)) all.push_back(c);
    ASSERT_EQ(all.size(), 5u);
    EXPECT_EQ(all[0].i, 1);
    EXPECT_EQ(all[0].j, 2);
    EXPECT_DOUBLE_EQ(all[0].normal_force, 10.5);
    EXPECT_DOUBLE_EQ(*all[0].tangential_force, 1.25);
    EXPECT_DOUBLE_EQ(*all[0].overlap, 2.5e-6);
    EXPECT_DOUBLE_EQ((*all[0].branch)[0], 0.003);
    EXPECT_FALSE(all[0].wall);
    EXPECT_DOUBLE_EQ((*all[2].branch)[1], -0.0028);
    EXPECT_TRUE(all[3].wall);
    EXPECT_EQ(all[3].j, 5);  // the kernel's j = -1, wall 5 (z_min)
    EXPECT_DOUBLE_EQ((*all[3].branch)[2], -0.001);
    EXPECT_TRUE(all[4].wall);
    EXPECT_EQ(all[4].j, 6);
    EXPECT_DOUBLE_EQ(all[4].normal_force, 2.0);
}

TEST(ContactCsv, SkipsOptionalConversionsWhenAskedButKeepsTheWallFlag) {
    contact_csv_reader reader(io_test::fixture("contacts_kernel.csv"), {false});
    contact_record c;
    ASSERT_TRUE(reader.next(c));
    EXPECT_FALSE(c.branch.has_value());
    EXPECT_FALSE(c.tangential_force.has_value());
    ASSERT_TRUE(reader.next(c) && reader.next(c) && reader.next(c));
    EXPECT_TRUE(c.wall);
}

TEST(ContactCsv, ReadsAMinimalTableWithCrLfAndSignedNumbers) {
    contact_csv_reader reader(io_test::fixture("contacts_minimal.csv"));
    EXPECT_FALSE(reader.has_branch());
    EXPECT_FALSE(reader.has_wall_flag());
    contact_record c;
    ASSERT_TRUE(reader.next(c));
    EXPECT_EQ(c.i, 5);
    EXPECT_DOUBLE_EQ(c.normal_force, 1.5);
    EXPECT_FALSE(c.wall);
    EXPECT_FALSE(c.overlap.has_value());
    ASSERT_TRUE(reader.next(c));
    EXPECT_DOUBLE_EQ(c.normal_force, 25.0);
    ASSERT_TRUE(reader.next(c));
    EXPECT_EQ(c.j, 5);
    EXPECT_DOUBLE_EQ(c.normal_force, 3.0);
    EXPECT_FALSE(reader.next(c));
}

TEST(ContactCsv, AZeroOneWallFlagKeepsTheWallIdOfJ) {
    const auto path = io_test::write_temp("flag.csv", "i,j,normal_force_N,wall\n4,0,2.5,1\n4,7,1.5,0\n");
    contact_csv_reader reader(path);
    contact_record c;
    ASSERT_TRUE(reader.next(c));
    EXPECT_TRUE(c.wall);
    EXPECT_EQ(c.j, 0);
    ASSERT_TRUE(reader.next(c));
    EXPECT_FALSE(c.wall);
    EXPECT_EQ(c.j, 7);
}

TEST(ContactCsv, AcceptsColumnsInAnyOrderAndIgnoresUnknownOnes) {
    const auto path = io_test::write_temp("reordered.csv",
                                          "normal_force_N,extra,j,i\n4.5,xyz,9,8\n");
    contact_csv_reader reader(path);
    contact_record c;
    ASSERT_TRUE(reader.next(c));
    EXPECT_EQ(c.i, 8);
    EXPECT_EQ(c.j, 9);
    EXPECT_DOUBLE_EQ(c.normal_force, 4.5);
}

TEST(ParticleCsv, ReadsTheKernelLayout) {
    particle_csv_reader reader(io_test::fixture("particles_kernel.csv"));
    std::vector<particle_record> all;
    particle_record p;
    while (reader.next(p)) all.push_back(p);
    ASSERT_EQ(all.size(), 4u);
    EXPECT_EQ(all[2].id, 3);
    EXPECT_DOUBLE_EQ(all[2].radius, 0.0018);
    EXPECT_DOUBLE_EQ(all[2].position[1], 0.0228);
    EXPECT_DOUBLE_EQ(all[2].position[2], 0.0125);
    EXPECT_DOUBLE_EQ(*all[2].max_normal_force, 7.25);
    EXPECT_FALSE(*all[2].active_flag);
    EXPECT_TRUE(*all[3].active_flag);
    EXPECT_DOUBLE_EQ(*all[3].max_normal_force, 0.0);
}

TEST(KernelTables, MaximaFromTheContactsMatchTheKernelsOwnColumn) {
    // kernel_corner_*.csv, cut from the second pair of tables of a no-crush
    // run of the bundled kernel (8943 spheres): the particles whose centres
    // lie within 12 mm of the x, y and z minimum walls, every contact touching them (walls
    // included) and the other end of each. For those corner particles the
    // contact list is complete, so the reduction must reproduce the kernel's
    // max_normal_force_N; the neighbours outside the corner miss contacts.
    particle_csv_reader particles(io_test::fixture("kernel_corner_particles.csv"));
    const particle_table table = read_particle_table(particles);
    contact_csv_reader contacts(io_test::fixture("kernel_corner_contacts.csv"));
    const particle_forces forces = reduce_max_forces(contacts, table);
    std::size_t corner = 0;
    for (std::size_t k = 0; k < table.size(); ++k) {
        const particle_record& p = table.particles()[k];
        if (!(p.position[0] < 0.012 && p.position[1] < 0.012 && p.position[2] < 0.012)) continue;
        ++corner;
        EXPECT_DOUBLE_EQ(forces.particles[k].max_normal_force, *p.max_normal_force) << "id " << p.id;
    }
    EXPECT_EQ(corner, 49u);
    EXPECT_EQ(forces.wall_contacts, 24u);
    EXPECT_EQ(forces.particle_contacts, 125u);
}
