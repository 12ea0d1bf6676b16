// Strength draws through the library's models, as the driver uses them.
#include "dem/simulation.hpp"
#include "dem/strength_draw.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <numeric>
#include <string>

namespace dem = crushprob::dem;

namespace {
std::string write_scene(const std::string& name, const std::string& json) {
    const std::string path = ::testing::TempDir() + "/" + name;
    std::ofstream(path) << json;
    return path;
}
}  // namespace

TEST(StrengthDraw, PaperEquationThreeFromASceneFile) {
    const std::string path = write_scene(
        "dem_eq3.json", R"({"strength": {"type": "power_law", "k": 0.0395, "exponent": -0.5, "min": 160, "max": 640}})");
    const dem::strength_draw draw = dem::strength_from_scene_file(path);
    const std::vector<double> radii(20000, 1.5e-3);
    const std::vector<double> s = dem::draw_strengths(draw, radii, 3);
    EXPECT_GE(*std::min_element(s.begin(), s.end()), 160.0);
    EXPECT_LE(*std::max_element(s.begin(), s.end()), 640.0);
    // Mean of the normalised h = k / sqrt(Phi) on [160, 640]:
    // (1/3)(640^1.5 - 160^1.5) / (640^0.5 - 160^0.5) = 373.33 N; the
    // standard error of 20000 draws is about 0.9 N.
    const double mean = std::accumulate(s.begin(), s.end(), 0.0) / static_cast<double>(s.size());
    const double expected = (std::pow(640.0, 1.5) - std::pow(160.0, 1.5)) / (3 * (std::sqrt(640.0) - std::sqrt(160.0)));
    EXPECT_NEAR(mean, expected, 5.0);
    // Same seed, same draws; another seed, other draws.
    EXPECT_EQ(s, dem::draw_strengths(draw, radii, 3));
    EXPECT_NE(s, dem::draw_strengths(draw, radii, 4));
    std::remove(path.c_str());
}

TEST(StrengthDraw, CharacteristicStressIsSigmaTimesDiameterSquared) {
    const dem::strength_draw draw = dem::characteristic_stress_strength(40e6);
    EXPECT_DOUBLE_EQ(draw(1e-3, 0.3), 40e6 * 4e-6);
    EXPECT_DOUBLE_EQ(draw(2e-3, 0.9), 40e6 * 16e-6);
    EXPECT_THROW(dem::characteristic_stress_strength(-4), dem::invalid_configuration);
}

TEST(StrengthDraw, BadSceneNamesTheField) {
    const std::string path = write_scene(
        "dem_bad.json", R"({"strength": {"type": "power_law", "k": 0.0395, "exponent": -0.5, "min": 160, "max": 64}})");
    try {
        dem::strength_from_scene_file(path);
        ADD_FAILURE() << "accepted max < min";
    } catch (const dem::invalid_configuration& e) {
        EXPECT_NE(std::string(e.what()).find("max"), std::string::npos) << e.what();
    }
    std::remove(path.c_str());
    EXPECT_THROW(dem::strength_from_scene_file(::testing::TempDir() + "/no_such_scene.json"), dem::invalid_configuration);
}
