// The CSV readers on the committed fixtures: values worked out from the
// fixture text by hand.
#include "io_test_support.hpp"

#include <crushprob/io/csv.hpp>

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
    EXPECT_EQ(all[3].j, 0);
    EXPECT_DOUBLE_EQ((*all[3].branch)[2], -0.001);
    EXPECT_TRUE(all[4].wall);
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
