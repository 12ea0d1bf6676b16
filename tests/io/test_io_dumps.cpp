// The LAMMPS and LIGGGHTS dump readers on the committed fixtures; expected
// values worked out by hand from the fixture text (see the comments).
#include "io_test_support.hpp"

#include <crushprob/io/lammps.hpp>
#include <crushprob/io/liggghts.hpp>
#include <crushprob/io/reduce.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

using namespace crushprob::io;

TEST(LammpsLocal, IteratesSnapshotsAndDropsNonTouchingPairs) {
    lammps_local_reader reader(io_test::fixture("lammps_contacts.dump"));
    contact_record c;
    ASSERT_TRUE(reader.next_snapshot());
    EXPECT_EQ(reader.timestep(), 1000);
    EXPECT_EQ(reader.announced_entries(), 3);
    EXPECT_DOUBLE_EQ(reader.box().upper[2], 0.05);
    EXPECT_FALSE(reader.box().periodic[0]);
    ASSERT_TRUE(reader.next(c));  // entry 1 (force 0) is not a contact
    EXPECT_EQ(c.i, 2);
    EXPECT_EQ(c.j, 3);
    EXPECT_DOUBLE_EQ(c.normal_force, 12.5);
    EXPECT_DOUBLE_EQ(*c.tangential_force, 0.5);  // |(0.3, -0.4, 0)|
    EXPECT_DOUBLE_EQ((*c.tangential_on_i)[1], -0.4);
    ASSERT_TRUE(reader.next(c));
    EXPECT_DOUBLE_EQ(c.normal_force, 8.0);
    EXPECT_FALSE(reader.next(c));
    EXPECT_EQ(reader.dropped_entries(), 1);

    ASSERT_TRUE(reader.next_snapshot());
    EXPECT_EQ(reader.timestep(), 2000);
    EXPECT_DOUBLE_EQ(reader.box().upper[2], 0.045);
    ASSERT_TRUE(reader.next(c));
    EXPECT_DOUBLE_EQ(c.normal_force, 20.25);
    EXPECT_DOUBLE_EQ(*c.tangential_force, 1.2);
    ASSERT_TRUE(reader.next(c));
    EXPECT_DOUBLE_EQ(c.normal_force, -0.5);  // tensile (damping) entries are kept
    EXPECT_FALSE(reader.next(c));
    EXPECT_FALSE(reader.next_snapshot());
}

TEST(LammpsLocal, SkipsUnitsAndTimeItemsAndReadsBoxesWithoutFlags) {
    // dump_modify units yes time yes, and the flagless BOX BOUNDS of old versions
    const auto path = io_test::write_temp(
        "units.dump",
        "ITEM: UNITS\nsi\nITEM: TIME\n0.0125\nITEM: TIMESTEP\n42\nITEM: NUMBER OF ENTRIES\n1\n"
        "ITEM: BOX BOUNDS\n0 1\n0 1\n0 2\n"
        "ITEM: ENTRIES c_ids[1] c_ids[2] c_pair[1]\n7 8 3.5\n");
    lammps_local_columns columns;
    columns.tangential_vector = {"", "", ""};
    lammps_local_reader reader(path, columns);
    ASSERT_TRUE(reader.next_snapshot());
    EXPECT_EQ(reader.timestep(), 42);
    EXPECT_FALSE(reader.box().periodic[2]);
    EXPECT_DOUBLE_EQ(reader.box().upper[2], 2.0);
    contact_record c;
    ASSERT_TRUE(reader.next(c));
    EXPECT_EQ(c.i, 7);
    EXPECT_DOUBLE_EQ(c.normal_force, 3.5);
}

TEST(LammpsLocal, RefusesColumnsWithoutAnyForce) {
    lammps_local_columns columns;
    columns.normal_force.clear();
    EXPECT_THROW(lammps_local_reader(io_test::fixture("lammps_contacts.dump"), columns),
                 crushprob::invalid_parameter);
}

TEST(LammpsLocal, SkipsTheUnreadRestOfASnapshot) {
    lammps_local_reader reader(io_test::fixture("lammps_contacts.dump"));
    contact_record c;
    ASSERT_TRUE(reader.next_snapshot());
    ASSERT_TRUE(reader.next(c));
    ASSERT_TRUE(reader.next_snapshot());
    EXPECT_EQ(reader.timestep(), 2000);
}

TEST(LammpsLocal, KeepsZeroForceEntriesWhenAskedAndTakesTheNormOfAForceVector) {
    lammps_local_columns columns;
    columns.normal_force.clear();
    columns.force_vector = {"c_pair[2]", "c_pair[3]", "c_pair[4]"};
    columns.tangential_vector = {"", "", ""};
    columns.keep_zero_force_entries = true;
    lammps_local_reader reader(io_test::fixture("lammps_contacts.dump"), columns);
    contact_record c;
    ASSERT_TRUE(reader.next_snapshot());
    ASSERT_TRUE(reader.next(c));
    EXPECT_EQ(c.i, 1);
    EXPECT_DOUBLE_EQ(c.normal_force, 0.0);
    ASSERT_TRUE(reader.next(c));
    EXPECT_DOUBLE_EQ(c.normal_force, 0.5);
    EXPECT_FALSE(c.tangential_force.has_value());
}

TEST(LammpsAtoms, ReadsRadiiPositionsAndWallContacts) {
    lammps_atom_columns columns;
    columns.walls.push_back({"bot", -1});
    lammps_atom_reader reader(io_test::fixture("lammps_atoms.dump"), columns);
    ASSERT_TRUE(reader.next_snapshot());
    EXPECT_EQ(reader.announced_atoms(), 3);
    particle_record p;
    ASSERT_TRUE(reader.next(p));
    EXPECT_EQ(p.id, 1);
    EXPECT_DOUBLE_EQ(p.radius, 0.0015);
    EXPECT_DOUBLE_EQ(p.position[2], 0.0014);
    ASSERT_EQ(reader.wall_contacts().size(), 1u);
    const contact_record& w = reader.wall_contacts()[0];
    // centre z 0.0014 above the point z 0: normal (0,0,1), force (0.3, 0, 4)
    EXPECT_TRUE(w.wall);
    EXPECT_EQ(w.i, 1);
    EXPECT_EQ(w.j, -1);
    EXPECT_DOUBLE_EQ(w.normal_force, 4.0);
    EXPECT_NEAR(*w.tangential_force, 0.3, 1e-12);
    EXPECT_NEAR((*w.tangential_on_i)[0], 0.3, 1e-12);
    EXPECT_NEAR((*w.tangential_on_i)[2], 0.0, 1e-12);
    EXPECT_DOUBLE_EQ((*w.branch)[2], -0.0014);
    EXPECT_NEAR(*w.overlap, 1e-4, 1e-15);
    ASSERT_TRUE(reader.next(p));
    EXPECT_TRUE(reader.wall_contacts().empty());
}

TEST(LammpsDumps, ReduceASnapshotWithItsWallContacts) {
    lammps_atom_columns columns;
    columns.walls.push_back({"bot", -1});
    lammps_atom_reader atoms(io_test::fixture("lammps_atoms.dump"), columns);
    lammps_local_reader contacts(io_test::fixture("lammps_contacts.dump"));
    ASSERT_TRUE(atoms.next_snapshot() && contacts.next_snapshot());
    ASSERT_TRUE(atoms.next_snapshot() && contacts.next_snapshot());
    ASSERT_EQ(atoms.timestep(), contacts.timestep());
    const lammps_atom_snapshot snapshot = read_atom_snapshot(atoms);
    const particle_table& table = snapshot.particles;
    ASSERT_EQ(snapshot.wall_contacts.size(), 1u);
    max_force_accumulator accumulator(table);
    accumulator.add_all(contacts);
    for (const auto& w : snapshot.wall_contacts) accumulator.add(w);
    const particle_forces& forces = accumulator.result();
    // snapshot 2000: (1,2) 20.25 N, (2,3) -0.5 N, atom 3 on the wall at 9.5 N;
    // the table order is the dump's: ids 3, 1, 2
    ASSERT_EQ(forces.particles.size(), 3u);
    EXPECT_EQ(forces.particles[0].id, 3);
    EXPECT_DOUBLE_EQ(forces.particles[0].max_normal_force, 9.5);
    EXPECT_EQ(forces.particles[0].contacts, 2u);
    EXPECT_DOUBLE_EQ(forces.particles[1].max_normal_force, 20.25);
    EXPECT_DOUBLE_EQ(forces.particles[2].max_normal_force, 20.25);
    EXPECT_EQ(forces.particle_contacts, 2u);
    EXPECT_EQ(forces.wall_contacts, 1u);
}

TEST(LiggghtsLayout, FollowsTheComputesFixedOrder) {
    const auto chosen = liggghts_layout::from_keywords({"force", "id", "pos"});
    EXPECT_EQ(*chosen.pos, 0u);
    EXPECT_EQ(*chosen.id, 6u);
    EXPECT_EQ(*chosen.force, 9u);
    EXPECT_FALSE(chosen.torque.has_value());
    EXPECT_EQ(chosen.values, 12u);
    // default: pos(6) vel(6) id(3) force(3) torque(3) history(3) contactArea(1)
    const auto defaults = liggghts_layout::from_keywords({});
    EXPECT_EQ(*defaults.id, 12u);
    EXPECT_EQ(*defaults.torque, 18u);
    EXPECT_EQ(*defaults.contact_area, 24u);
    EXPECT_EQ(defaults.values, 25u);
    EXPECT_THROW(liggghts_layout::from_keywords({"forces"}), crushprob::invalid_parameter);
}

TEST(LiggghtsLocal, ProjectsTheContactForceOnTheMinimumImageNormal) {
    liggghts_local_reader reader(io_test::fixture("liggghts_pos_id_force.dump"), "cpgl",
                                 liggghts_layout::from_keywords({"pos", "id", "force"}));
    ASSERT_TRUE(reader.next_snapshot());
    EXPECT_EQ(reader.timestep(), 500);
    EXPECT_TRUE(reader.box().periodic[0]);
    contact_record c;
    ASSERT_TRUE(reader.next(c));
    // branch (3, 4, 0) mm, n = (0.6, 0.8, 0), F = (6, 8, 5): F.n = 10, |F - 10 n| = 5
    EXPECT_EQ(c.i, 1);
    EXPECT_EQ(c.j, 2);
    EXPECT_NEAR(c.normal_force, 10.0, 1e-12);
    EXPECT_NEAR(*c.tangential_force, 5.0, 1e-12);
    ASSERT_TRUE(reader.next(c));
    // x 0.5 mm and 9.5 mm in a periodic 10 mm box: branch -1 mm along x;
    // F = (-2, 0, 1): normal 2, tangential 1
    EXPECT_EQ(c.i, 3);
    EXPECT_NEAR((*c.branch)[0], -0.001, 1e-15);
    EXPECT_NEAR(c.normal_force, 2.0, 1e-12);
    EXPECT_NEAR(*c.tangential_force, 1.0, 1e-12);
    EXPECT_FALSE(reader.next(c));
    EXPECT_FALSE(reader.next_snapshot());
}

TEST(LiggghtsLocal, ReadsARealLiggghts38Dump) {
    // tests/io/data/liggghts_real.in: spheres of radius 1 mm, 4 at (0.5, 6.2, 5) mm,
    // 1 at (2, 5, 5), 2 at (3.7, 5, 5), 3 at (9.2, 5, 5), x periodic with length 10 mm.
    liggghts_local_reader reader(io_test::fixture("liggghts_real_pos_id_force.dump"), "cpgl",
                                 liggghts_layout::from_keywords({"pos", "id", "force"}));
    ASSERT_TRUE(reader.next_snapshot());
    EXPECT_EQ(reader.timestep(), 0);
    EXPECT_TRUE(reader.box().periodic[0]);
    EXPECT_FALSE(reader.box().periodic[1]);
    contact_record c;
    ASSERT_TRUE(reader.next(c));
    // 4-3 across the periodic face: branch (9.2 - 0.5 - 10, 5 - 6.2, 0) mm;
    // F = (0.0470133986, 0.04339698332, 0) N:
    // F.l/|l| = (-0.0470133986*1.3 - 0.04339698332*1.2)/sqrt(1.3^2 + 1.2^2) = -0.0639804 N
    EXPECT_EQ(c.i, 4);
    EXPECT_EQ(c.j, 3);
    EXPECT_NEAR((*c.branch)[0], -0.0013, 1e-12);
    EXPECT_NEAR((*c.branch)[1], -0.0012, 1e-12);
    EXPECT_NEAR(c.normal_force, 0.0639804, 1e-6);
    EXPECT_LT(*c.tangential_force, 1e-6);  // at rest: the force is along the line of centres
    ASSERT_TRUE(reader.next(c));
    // 4-1: branch (1.5, -1.2, 0) mm, F = (-0.01711307423, 0.01369045938, 0) N:
    // |F.l|/|l| = (0.01711307423*1.5 + 0.01369045938*1.2)/sqrt(1.5^2 + 1.2^2) = 0.0219156 N
    EXPECT_EQ(c.i, 4);
    EXPECT_EQ(c.j, 1);
    EXPECT_NEAR(c.normal_force, 0.0219156, 1e-6);
    ASSERT_TRUE(reader.next(c));
    EXPECT_EQ(c.i, 1);
    EXPECT_EQ(c.j, 2);
    EXPECT_NEAR((*c.branch)[0], 0.0017, 1e-12);
    EXPECT_NEAR(c.normal_force, 0.08315711492, 1e-12);
    EXPECT_FALSE(reader.next(c));
    ASSERT_TRUE(reader.next_snapshot());
    EXPECT_EQ(reader.timestep(), 1);
    ASSERT_TRUE(reader.next(c) && reader.next(c) && reader.next(c));
    // a tangential force of 3.57e-6 N has built up between 1 and 2
    EXPECT_NEAR(*c.tangential_force, 3.567631784e-06, 1e-9);
    EXPECT_NEAR((*c.tangential_on_i)[1], 3.567631784e-06, 1e-9);
    EXPECT_FALSE(reader.next_snapshot());
}

// tests/io/data/liggghts_wall_real.in: spheres of radius 1 mm; 1 at (3, 5, 0.95) mm
// and 2 at (4.9, 5, 0.95) mm on the bottom mesh (z = 0, mesh 0), 2 sliding
// along +x; 3 at (7, 5.5, 3.25) mm under the top mesh (z = 4.2 mm, mesh 1).
TEST(LiggghtsWall, ReadsARealLiggghts38WallDump) {
    liggghts_local_reader reader(io_test::fixture("liggghts_wall_pos_id_force.dump"), "cw",
                                 liggghts_layout::from_keywords({"pos", "id", "force"}),
                                 liggghts_contacts::wall);
    EXPECT_EQ(reader.kind(), liggghts_contacts::wall);
    ASSERT_TRUE(reader.next_snapshot());
    contact_record c;
    ASSERT_TRUE(reader.next(c));
    EXPECT_TRUE(c.wall);
    EXPECT_EQ(c.i, 1);
    EXPECT_EQ(c.j, 0);  // the bottom mesh
    // branch from the centre to the contact point (3, 5, 0) mm
    EXPECT_NEAR((*c.branch)[2], -0.00095, 1e-15);
    EXPECT_NEAR((*c.branch)[0], 0.0, 1e-15);
    // F = (0, 0, 0.02100710278) N pushes the sphere up, away from the wall
    EXPECT_NEAR(c.normal_force, 0.02100710278, 1e-13);
    EXPECT_NEAR(*c.tangential_force, 0.0, 1e-15);
    ASSERT_TRUE(reader.next(c));
    EXPECT_EQ(c.i, 2);
    EXPECT_EQ(c.j, 0);
    // F = (-0.0004747358816, 0, 0.02100710278) N: friction opposes the +x sliding
    EXPECT_NEAR(c.normal_force, 0.02100710278, 1e-13);
    EXPECT_NEAR(*c.tangential_force, 0.0004747358816, 1e-15);
    EXPECT_NEAR((*c.tangential_on_i)[0], -0.0004747358816, 1e-15);
    ASSERT_TRUE(reader.next(c));
    EXPECT_EQ(c.i, 3);
    EXPECT_EQ(c.j, 1);  // the top mesh
    EXPECT_NEAR((*c.branch)[2], 0.00095, 1e-15);
    EXPECT_NEAR(c.normal_force, 0.02100710278, 1e-13);
    EXPECT_FALSE(reader.next(c));
    ASSERT_TRUE(reader.next_snapshot());
    EXPECT_EQ(reader.timestep(), 1);
    ASSERT_TRUE(reader.next(c) && reader.next(c) && reader.next(c));
    EXPECT_FALSE(reader.next(c));
    EXPECT_FALSE(reader.next_snapshot());
}

// The same run with `pos id force force_normal delta`: LIGGGHTS's own normal
// force and overlap against the reader's projection of `force` on the branch
// vector and r - |branch| of the first dump.
TEST(LiggghtsWall, ProjectionAgreesWithTheComputesOwnNormalForceAndOverlap) {
    liggghts_local_reader projected(io_test::fixture("liggghts_wall_pos_id_force.dump"), "cw",
                                    liggghts_layout::from_keywords({"pos", "id", "force"}),
                                    liggghts_contacts::wall);
    liggghts_local_reader direct(
        io_test::fixture("liggghts_wall_pos_id_force_normal_delta.dump"), "cw",
        liggghts_layout::from_keywords({"delta", "force_normal", "id", "pos", "force"}),
        liggghts_contacts::wall);
    const double radius = 0.001;
    std::size_t compared = 0;
    while (projected.next_snapshot()) {
        ASSERT_TRUE(direct.next_snapshot());
        ASSERT_EQ(projected.timestep(), direct.timestep());
        contact_record a, b;
        while (projected.next(a)) {
            ASSERT_TRUE(direct.next(b));
            EXPECT_EQ(a.i, b.i);
            EXPECT_EQ(a.j, b.j);
            EXPECT_NEAR(a.normal_force, b.normal_force, 1e-9 * b.normal_force);
            ASSERT_TRUE(b.overlap.has_value());
            EXPECT_NEAR(radius - std::sqrt((*a.branch)[0] * (*a.branch)[0] + (*a.branch)[1] * (*a.branch)[1] +
                                           (*a.branch)[2] * (*a.branch)[2]),
                        *b.overlap, 1e-13);
            ++compared;
        }
        EXPECT_FALSE(direct.next(b));
    }
    EXPECT_FALSE(direct.next_snapshot());
    EXPECT_EQ(compared, 6u);
}

TEST(LiggghtsWall, WallContactsCountForTheirParticleInTheReduction) {
    particle_table table;
    particle_record p;
    p.radius = 0.001;
    for (particle_id id : {1, 2, 3, 4}) {
        p.id = id;
        table.add(p);
    }
    liggghts_local_reader reader(io_test::fixture("liggghts_wall_pos_id_force.dump"), "cw",
                                 liggghts_layout::from_keywords({"pos", "id", "force"}),
                                 liggghts_contacts::wall);
    ASSERT_TRUE(reader.next_snapshot());
    const particle_forces forces = reduce_max_forces(reader, table);
    EXPECT_EQ(forces.wall_contacts, 3u);
    EXPECT_EQ(forces.particle_contacts, 0u);
    for (std::size_t k = 0; k < 3; ++k) {
        EXPECT_NEAR(forces.particles[k].max_normal_force, 0.02100710278, 1e-13) << k;
        EXPECT_EQ(forces.particles[k].contacts, 1u);
    }
    EXPECT_EQ(forces.particles[3].max_normal_force, 0.0);  // particle 4 touches nothing
}
