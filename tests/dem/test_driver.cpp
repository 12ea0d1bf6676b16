// crushprob-dem as a user runs it: a tiny sample end to end, the exact
// column headers of issue 3, no non-finite number in any table.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#ifndef CRUSHPROB_DEM_DRIVER
#error "CRUSHPROB_DEM_DRIVER must name the crushprob-dem executable"
#endif

namespace {

std::vector<std::string> read_lines(const std::string& path) {
    std::ifstream in(path);
    std::vector<std::string> lines;
    for (std::string line; std::getline(in, line);) lines.push_back(line);
    return lines;
}

void expect_all_finite(const std::vector<std::string>& lines, const std::string& file) {
    for (std::size_t k = 1; k < lines.size(); ++k) {
        std::stringstream row(lines[k]);
        for (std::string cell; std::getline(row, cell, ',');) {
            const double v = std::strtod(cell.c_str(), nullptr);
            ASSERT_TRUE(std::isfinite(v)) << file << " line " << k + 1 << ": " << lines[k];
        }
    }
}

// One file per test: ctest runs the Driver tests in parallel, and a shared
// file let one test's run truncate the stderr another was about to read.
std::string stderr_path() {
    return ::testing::TempDir() + "/dem_driver_" +
           ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".stderr";
}

int run(const std::string& arguments) {
    return std::system((std::string(CRUSHPROB_DEM_DRIVER) + " " + arguments + " 2> " + stderr_path()).c_str());
}

std::string first_stderr_line() {
    const auto lines = read_lines(stderr_path());
    return lines.empty() ? std::string("<stderr empty>") : lines.front();
}

}  // namespace

TEST(Driver, TinyCrushingRunWritesTheTablesOfTheIssue) {
    const std::string out = ::testing::TempDir() + "/dem_driver_out";
    std::filesystem::remove_all(out);
    const int status = run("--particles 300 --width 0.018 --growth-steps 3000 --settle-steps 2000 --strain-max 0.01 "
                           "--rate 0.5 --series-every 200 --crush stress:8e6 --crush-margin-diameters 1 --prep-max-stress inf "
                           "--snapshots-at-stress 1,1e12 --out " + out);
    ASSERT_EQ(status, 0);
    const auto series = read_lines(out + "/series.csv");
    ASSERT_GT(series.size(), 5u);
    EXPECT_EQ(series[0],
              "step,time_s,strain,stress_axial_Pa,stress_love_weber_Pa,F_mean_max_N,coordination,crushed,"
              "crushed_fraction_active,unbalanced_ratio");
    expect_all_finite(series, "series.csv");
    const auto crushes = read_lines(out + "/crushes.csv");
    ASSERT_GE(crushes.size(), 1u);
    EXPECT_EQ(crushes[0], "step,strain,F_mean_max_N,id,radius_m,force_N,strength_N");
    expect_all_finite(crushes, "crushes.csv");
    const auto particles = read_lines(out + "/particles_1.csv");
    ASSERT_GT(particles.size(), 250u);
    EXPECT_EQ(particles[0], "id,radius_m,x_m,y_m,z_m,max_normal_force_N,active");
    expect_all_finite(particles, "particles_1.csv");
    const auto contacts = read_lines(out + "/contacts_1.csv");
    ASSERT_GT(contacts.size(), 100u);
    EXPECT_EQ(contacts[0], "i,j,normal_force_N,tangential_force_N,overlap_m,branch_x_m,branch_y_m,branch_z_m,wall");
    expect_all_finite(contacts, "contacts_1.csv");
    // 1e12 Pa is never reached: one snapshot only.
    EXPECT_FALSE(std::filesystem::exists(out + "/particles_2.csv"));
    std::filesystem::remove_all(out);
}

TEST(Driver, BadOptionsFailBeforeAnyStepNamingTheParameter) {
    EXPECT_NE(run("--particles 300 --width 0.018 --crush stress:abc --out " + ::testing::TempDir()), 0);
    EXPECT_NE(first_stderr_line().find("--crush"), std::string::npos) << first_stderr_line();
    EXPECT_NE(run("--particles 300 --width 0.018 --crush explode --out " + ::testing::TempDir()), 0);
    EXPECT_NE(first_stderr_line().find("'explode'"), std::string::npos) << first_stderr_line();
    EXPECT_NE(run("--particles 300 --width 0.018 --timestep-factor 0.5 --out " + ::testing::TempDir()), 0);
    EXPECT_NE(first_stderr_line().find("timestep"), std::string::npos) << first_stderr_line();
    EXPECT_NE(run("--particles 300 --width 0.018 --vector-loops sse --out " + ::testing::TempDir()), 0);
    EXPECT_NE(first_stderr_line().find("'--vector-loops'"), std::string::npos) << first_stderr_line();
    EXPECT_NE(first_stderr_line().find("'sse'"), std::string::npos) << first_stderr_line();
}

TEST(Driver, RunFromAStateFileEqualsTheRunThatWroteIt) {
    // The first run prepares the sample and writes it (--prepared), then
    // compresses; the second loads the file and compresses: the same series,
    // crushes and final state to the bit, although the second runs the
    // portable loops and the first the widest vector loops the CPU has.
    const std::string dir = ::testing::TempDir() + "/dem_driver_state";
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    const std::string common = "--particles 300 --width 0.018 --growth-steps 3000 --settle-steps 2000 "
                               "--strain-max 0.004 --rate 0.5 --series-every 100 --crush stress:8e6 "
                               "--crush-margin-diameters 1 --prep-max-stress inf --prepared " + dir + "/sample.state";
    ASSERT_EQ(run(common + " --out " + dir + "/a --save-final " + dir + "/a.state"), 0);
    ASSERT_EQ(run(common + " --vector-loops portable --out " + dir + "/b --save-final " + dir + "/b.state"), 0);
    const auto series = read_lines(dir + "/a/series.csv");
    ASSERT_GT(series.size(), 10u);
    EXPECT_EQ(series, read_lines(dir + "/b/series.csv"));
    EXPECT_EQ(read_lines(dir + "/a/crushes.csv"), read_lines(dir + "/b/crushes.csv"));
    std::ifstream a(dir + "/a.state", std::ios::binary), b(dir + "/b.state", std::ios::binary);
    const std::string bytes_a((std::istreambuf_iterator<char>(a)), std::istreambuf_iterator<char>());
    const std::string bytes_b((std::istreambuf_iterator<char>(b)), std::istreambuf_iterator<char>());
    ASSERT_GT(bytes_a.size(), 1000u);
    EXPECT_TRUE(bytes_a == bytes_b) << "final states differ";
    std::filesystem::remove_all(dir);
}
