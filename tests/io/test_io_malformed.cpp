// Every malformed input raises parse_error naming the file, line and column.
#include "io_test_support.hpp"

#include <crushprob/io/csv.hpp>
#include <crushprob/io/lammps.hpp>
#include <crushprob/io/liggghts.hpp>
#include <crushprob/io/reduce.hpp>

#include <gtest/gtest.h>

#include <string>

using namespace crushprob::io;
using io_test::expect_parse_error;
using io_test::write_temp;

namespace {

// Reads every contact of a CSV text.
void read_contacts(const std::string& name, const std::string& text) {
    contact_csv_reader reader(write_temp(name, text));
    contact_record c;
    while (reader.next(c)) {
    }
}

void read_particles(const std::string& name, const std::string& text) {
    particle_csv_reader reader(write_temp(name, text));
    particle_record p;
    while (reader.next(p)) {
    }
}

void read_local_dump(const std::string& name, const std::string& text) {
    lammps_local_reader reader(write_temp(name, text));
    contact_record c;
    while (reader.next_snapshot())
        while (reader.next(c)) {
        }
}

const std::string local_header =
    "ITEM: TIMESTEP\n100\nITEM: NUMBER OF ENTRIES\n3\nITEM: BOX BOUNDS ff ff ff\n"
    "0 1\n0 1\n0 1\n";
const std::string local_columns = "ITEM: ENTRIES index c_ids[1] c_ids[2] c_pair[1] c_pair[2] c_pair[3] c_pair[4]\n";

}  // namespace

TEST(Malformed, TruncatedLastLine) {
    expect_parse_error([] { read_contacts("trunc.csv", "i,j,normal_force_N\n1,2,3.5\n4,5"); }, 3, 0,
                       "expected 3 fields, found 2 (truncated line?)");
}

TEST(Malformed, TooManyFieldsPointsAtTheFirstExtraOne) {
    expect_parse_error([] { read_contacts("wide.csv", "i,j,normal_force_N\n1,2,3,4\n"); }, 2, 7,
                       "expected 3 fields, found 4");
}

TEST(Malformed, NonNumericForce) {
    expect_parse_error([] { read_contacts("nan.csv", "i,j,normal_force_N\n1,2,3\n1, 2, abc\n"); },
                       3, 7, "field 'normal_force_N': 'abc' is not a number");
}

TEST(Malformed, NonFiniteForce) {
    expect_parse_error([] { read_contacts("inf.csv", "i,j,normal_force_N\n1,2,inf\n"); }, 2, 5,
                       "is not finite");
}

TEST(Malformed, NumberWithTrailingText) {
    expect_parse_error([] { read_contacts("trail.csv", "i,j,normal_force_N\n1,2,3.5N\n"); }, 2, 5,
                       "'3.5N' is not a number");
}

TEST(Malformed, NonIntegerAndRoundedIds) {
    expect_parse_error([] { read_contacts("id.csv", "i,j,normal_force_N\n1.5,2,3\n"); }, 2, 1,
                       "field 'i': '1.5' is not an integer id");
    expect_parse_error([] { read_contacts("idexp.csv", "i,j,normal_force_N\n1,1.23457e+06,3\n"); },
                       2, 3, "the writer rounded it");
}

TEST(Malformed, MissingHeader) {
    expect_parse_error([] { read_contacts("nohead.csv", "1,2,3.0\n2,3,4.0\n"); }, 1, 1,
                       "header lacks required column 'i'");
}

TEST(Malformed, EmptyFile) {
    expect_parse_error([] { read_contacts("empty.csv", ""); }, 1, 0, "empty file");
}

TEST(Malformed, DuplicateColumnName) {
    expect_parse_error([] { read_contacts("dupcol.csv", "i,j,normal_force_N,j\n"); }, 1, 20,
                       "column name 'j' appears twice");
}

TEST(Malformed, IncompleteBranchColumns) {
    expect_parse_error(
        [] { read_contacts("branch.csv", "i,j,normal_force_N,branch_x_m\n1,2,3,0.1\n"); }, 1, 1,
        "lacks required column 'branch_y_m'");
}

TEST(Malformed, NegativeOrFractionalWallNumber) {
    expect_parse_error([] { read_contacts("wallneg.csv", "i,j,normal_force_N,wall\n1,2,3,-2\n"); }, 2,
                       7, "field 'wall' must be 0 or a positive wall number");
    expect_parse_error([] { read_contacts("wallfrac.csv", "i,j,normal_force_N,wall\n1,2,3,0.5\n"); },
                       2, 7, "field 'wall': '0.5' is not an integer id");
}

TEST(Malformed, EmptyLineInTheMiddle) {
    expect_parse_error([] { read_contacts("blank.csv", "i,j,normal_force_N\n1,2,3\n\n2,3,4\n"); }, 3,
                       0, "found 1");
}

TEST(Malformed, DuplicateParticleId) {
    expect_parse_error(
        [] {
            read_particles("dup.csv",
                           "id,radius_m,x_m,y_m,z_m\n1,0.001,0,0,0\n2,0.001,0,0,0\n1,0.002,0,0,0\n");
        },
        4, 1, "duplicate particle id 1 (first on line 2)");
}

TEST(Malformed, NonPositiveRadius) {
    expect_parse_error([] { read_particles("rad.csv", "id,radius_m,x_m,y_m,z_m\n1,-0.001,0,0,0\n"); },
                       2, 3, "'radius_m' must be positive");
}

TEST(Malformed, UnknownAtomIdInTheReduction) {
    particle_table table;
    for (particle_id id : {1, 2}) {
        particle_record p;
        p.id = id;
        p.radius = 0.001;
        table.add(p);
    }
    expect_parse_error(
        [&] {
            contact_csv_reader reader(
                write_temp("unknown.csv", "i,j,normal_force_N\n1,2,3\n1,99,4\n"));
            reduce_max_forces(reader, table);
        },
        3, 3, "particle id 99 is not in the particle table");
    expect_parse_error(
        [&] {
            lammps_local_reader reader(write_temp(
                "unknown.dump", local_header + local_columns + "1 1 2 5 0 0 0\n2 7 1 5 0 0 0\n3 1 2 1 0 0 0\n"));
            ASSERT_TRUE(reader.next_snapshot());
            reduce_max_forces(reader, table);
        },
        11, 3, "particle id 7 is not in the particle table");
}

TEST(Malformed, LammpsSnapshotCutShort) {
    expect_parse_error(
        [] { read_local_dump("short.dump", local_header + local_columns + "1 1 2 5 0 0 0\n2 2 3 4 0 0 0\n"); },
        12, 0, "3 lines announced, 2 found");
}

TEST(Malformed, LammpsSnapshotWithFewerEntriesThanAnnounced) {
    expect_parse_error(
        [] {
            read_local_dump("fewer.dump", local_header + local_columns + "1 1 2 5 0 0 0\n" +
                                              local_header + local_columns);
        },
        11, 1, "announced 3 lines but a new item starts after 1");
}

TEST(Malformed, LammpsMissingColumn) {
    expect_parse_error(
        [] {
            read_local_dump("nocol.dump", local_header +
                                              "ITEM: ENTRIES index c_ids[2] c_pair[1]\n1 2 5\n");
        },
        9, 1, "lacks required column 'c_ids[1]'");
}

TEST(Malformed, LammpsWrongColumnCount) {
    expect_parse_error(
        [] { read_local_dump("cols.dump", local_header + local_columns + "1 1 2 5 0 0\n"); }, 10, 0,
        "expected 7 fields, found 6 (truncated line?)");
}

TEST(Malformed, LammpsNonNumericField) {
    expect_parse_error(
        [] { read_local_dump("nonnum.dump", local_header + local_columns + "1 1 2 5.0x 0 0 0\n"); },
        10, 7, "field 'c_pair[1]': '5.0x' is not a number");
}

TEST(Malformed, LammpsBadHeaderLines) {
    expect_parse_error([] { read_local_dump("garbage.dump", "hello\n"); }, 1, 1,
                       "expected 'ITEM: TIMESTEP'");
    expect_parse_error([] { read_local_dump("step.dump", "ITEM: TIMESTEP\nabc\n"); }, 2, 1,
                       "'abc' is not an integer id");
    expect_parse_error(
        [] { read_local_dump("atomsitem.dump", "ITEM: TIMESTEP\n1\nITEM: NUMBER OF ATOMS\n1\n"); }, 3,
        1, "expected 'ITEM: NUMBER OF ENTRIES'");
    expect_parse_error([] { read_local_dump("eof.dump", "ITEM: TIMESTEP\n1\n"); }, 3, 0,
                       "file ends inside a snapshot header");
    expect_parse_error(
        [] {
            read_local_dump("tri.dump",
                            "ITEM: TIMESTEP\n1\nITEM: NUMBER OF ENTRIES\n0\nITEM: BOX BOUNDS xy xz yz ff ff ff\n");
        },
        5, 0, "triclinic dumps are not supported");
}

TEST(Malformed, LammpsDuplicateAtomId) {
    expect_parse_error(
        [] {
            lammps_atom_reader reader(write_temp(
                "dupatom.dump",
                "ITEM: TIMESTEP\n1\nITEM: NUMBER OF ATOMS\n2\nITEM: BOX BOUNDS ff ff ff\n0 1\n0 1\n0 1\n"
                "ITEM: ATOMS id radius x y z\n4 0.001 0 0 0\n4 0.001 0 0 0\n"));
            particle_record p;
            ASSERT_TRUE(reader.next_snapshot());
            while (reader.next(p)) {
            }
        },
        11, 1, "duplicate atom id 4 in one snapshot (first on line 10)");
}

TEST(Malformed, LiggghtsMissingComputeColumn) {
    expect_parse_error(
        [] {
            liggghts_local_reader reader(
                write_temp("lig.dump", "ITEM: TIMESTEP\n1\nITEM: NUMBER OF ENTRIES\n0\n"
                                       "ITEM: BOX BOUNDS ff ff ff\n0 1\n0 1\n0 1\nITEM: ENTRIES c_x[1]\n"),
                "cpgl", liggghts_layout::from_keywords({"force_normal", "id"}));
            reader.next_snapshot();
        },
        9, 1, "lacks required column 'c_cpgl[1]'");
}

// A wall/gran/local dump read as pair/gran/local: the periodic-image flag
// column holds particle ids. Particle 1 passes for a flag; particle 2, on the
// second data line (line 11), is refused at the ninth field (column 41).
TEST(Malformed, LiggghtsWallDumpReadAsPairContacts) {
    expect_parse_error(
        [] {
            liggghts_local_reader reader(io_test::fixture("liggghts_wall_pos_id_force.dump"), "cw",
                                         liggghts_layout::from_keywords({"pos", "id", "force"}));
            ASSERT_TRUE(reader.next_snapshot());
            contact_record c;
            while (reader.next(c)) {
            }
        },
        11, 41, "'c_cw[9]' is 2, not the 0/1 periodic-image flag of compute pair/gran/local");
}

TEST(Malformed, LiggghtsWallNegativeMeshIndex) {
    expect_parse_error(
        [] {
            liggghts_local_reader reader(
                write_temp("wall.dump", "ITEM: TIMESTEP\n1\nITEM: NUMBER OF ENTRIES\n1\n"
                                        "ITEM: BOX BOUNDS ff ff ff\n0 1\n0 1\n0 1\n"
                                        "ITEM: ENTRIES c_w[1] c_w[2] c_w[3] c_w[4] c_w[5] c_w[6]\n"
                                        "-1 0 7 0 0 2.5\n"),
                "w", liggghts_layout::from_keywords({"id", "force_normal"}), liggghts_contacts::wall);
            ASSERT_TRUE(reader.next_snapshot());
            contact_record c;
            reader.next(c);
        },
        10, 1, "the mesh index 'c_w[1]' must be non-negative");
}

TEST(Malformed, LiggghtsWallUnknownParticleNamesItsColumn) {
    particle_table table;
    particle_record p;
    p.id = 1;
    p.radius = 0.001;
    table.add(p);
    expect_parse_error(
        [&table] {
            liggghts_local_reader reader(io_test::fixture("liggghts_wall_pos_id_force.dump"), "cw",
                                         liggghts_layout::from_keywords({"pos", "id", "force"}),
                                         liggghts_contacts::wall);
            ASSERT_TRUE(reader.next_snapshot());
            reduce_max_forces(reader, table);
        },
        11, 41, "particle id 2 is not in the particle table");
}

TEST(Malformed, MissingFileIsAFileError) {
    EXPECT_THROW(contact_csv_reader("/nonexistent/crushprob/contacts.csv"), file_error);
}
