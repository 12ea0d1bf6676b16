// Scene files: every documented type parses into the model it names, and
// malformed documents are rejected naming the field.

#include <crushprob/io/scene_file.hpp>

#include <crushprob_test_support.hpp>

using crushprob_test::throws_naming;
using nlohmann::json;

namespace {
const json eq3 = {{"type", "power_law"}, {"k", 0.0395}, {"exponent", -0.5}, {"min", 160}, {"max", 640}};
const json eq2 = {{"type", "exponential_tail"}, {"alpha", 247}, {"beta", 3.77}, {"f_min", 2}};
const json eq11 = {{"type", "two_regime"}, {"A1", 0.74}, {"mu", 0.40}, {"sigma", 0.34}, {"A2", 20.3},
                   {"B2", -4.67}, {"theta_deg", -41.6}, {"u_break", 0.9}};
const json radii = {{"type", "uniform_radius"}, {"min", 1e-3}, {"max", 2e-3}};
}  // namespace

TEST(SceneFile, EveryForceTypeParsesIntoItsModel) {
    auto scene = crushprob::io::parse_scene({{"force", eq2}, {"strength", eq3}});
    ASSERT_TRUE(std::holds_alternative<crushprob::exponential_tail_force<double>>(scene.force));
    EXPECT_EQ(std::get<crushprob::exponential_tail_force<double>>(scene.force).beta(), 3.77);
    EXPECT_TRUE(std::holds_alternative<crushprob::no_size_model>(scene.size));

    const json eq1 = {{"type", "power_exponential"}, {"a", 2.6}, {"b", 53}, {"c", 15}, {"d", 54}, {"normalise", true}};
    scene = crushprob::io::parse_scene({{"force", eq1}, {"strength", eq3}});
    const auto& g = std::get<crushprob::power_exponential_force<double>>(scene.force);
    EXPECT_NEAR(g.mass(), 1.0, 1e-14);  // normalise: true shifts d by ln(0.39979)
    EXPECT_NEAR(g.d(), 54 + std::log(0.399790), 2e-6);

    scene = crushprob::io::parse_scene({{"force", eq11}, {"strength", {{"type", "characteristic_stress"}, {"sigma", 40e6}}},
                                        {"size", radii}});
    EXPECT_EQ(std::get<crushprob::two_regime_force<double>>(scene.force).theta_deg(), -41.6);
    EXPECT_EQ(std::get<crushprob::uniform_radius<double>>(scene.size).radius_max(), 2e-3);
}

TEST(SceneFile, EveryStrengthTypeParsesIntoItsModel) {
    using namespace crushprob;
    auto strength = [](const json& s) { return io::parse_scene({{"force", eq11}, {"strength", s}, {"size", radii}}).strength; };
    EXPECT_EQ(std::get<weibull_strength<double>>(strength({{"type", "weibull"}, {"shape", 3}, {"scale", 300}})).shape(), 3);
    EXPECT_EQ(std::get<weibull_characteristic_stress_strength<double>>(
                  strength({{"type", "weibull_characteristic_stress"}, {"shape", 3}, {"sigma0", 40e6}, {"reference_radius", 1.5e-3}}))
                  .sigma0(),
              40e6);
    EXPECT_EQ(std::get<uniform_strength<double>>(strength({{"type", "uniform"}, {"min", 100}, {"max", 600}})).upper(), 600);
    EXPECT_EQ(std::get<lognormal_strength<double>>(strength({{"type", "lognormal"}, {"log_mean", 5.8}, {"log_sd", 0.3}})).lower(), 0);
    EXPECT_EQ(std::get<characteristic_stress_strength<double>>(strength({{"type", "characteristic_stress"}, {"sigma", 40e6}}))
                  .strength(1e-3),
              160);
}

TEST(SceneFile, RunTimeSceneGivesTheSameProbabilityAsTheCompiledOne) {
    const auto scene = crushprob::io::parse_scene({{"force", eq11}, {"strength", {{"type", "characteristic_stress"}, {"sigma", 40e6}}},
                                                   {"size", radii}});
    const auto compiled = crushprob::make_scene(crushprob::two_regime_force<double>(0.74, 0.40, 0.34, 20.3, -4.67, -41.6, 0.9),
                                                crushprob::characteristic_stress_strength<double>(40e6),
                                                crushprob::uniform_radius<double>(1e-3, 2e-3));
    EXPECT_EQ(crushprob::io::crush_probability(scene, 60.0).value, crushprob::crush_probability(compiled, 60.0).value);
}

TEST(SceneFile, MalformedDocumentsAreRejectedNamingTheField) {
    using crushprob::io::parse_scene;
    using crushprob::io::scene_error;
    EXPECT_TRUE(throws_naming<scene_error>([] { parse_scene({{"strength", eq3}}); }, {"'force'", "missing"}));
    EXPECT_TRUE(throws_naming<scene_error>([] { parse_scene({{"force", eq2}}); }, {"'strength'", "missing"}));
    EXPECT_TRUE(throws_naming<scene_error>([] { parse_scene({{"force", eq2}, {"strength", eq3}, {"extra", 1}}); }, {"'extra'"}));
    EXPECT_TRUE(throws_naming<scene_error>([] { parse_scene(json::array()); }, {"top level"}));
    EXPECT_TRUE(throws_naming<scene_error>([] { parse_scene({{"force", 3}, {"strength", eq3}}); }, {"'force'", "object"}));
    EXPECT_TRUE(throws_naming<scene_error>([] { parse_scene({{"force", {{"alpha", 1}}}, {"strength", eq3}}); }, {"'force.type'"}));
    json bad = eq2;
    bad["beta"] = -1;
    EXPECT_TRUE(throws_naming<scene_error>([&] { parse_scene({{"force", bad}, {"strength", eq3}}); }, {"force", "'beta'", "-1"}));
    bad = eq3;
    bad["min"] = 700;
    EXPECT_TRUE(throws_naming<scene_error>([&] { parse_scene({{"force", eq2}, {"strength", bad}}); }, {"strength", "'max'"}));
    bad = eq11;
    bad["normalise"] = "yes";
    EXPECT_TRUE(throws_naming<scene_error>([&] { parse_scene({{"force", bad}, {"strength", eq3}, {"size", radii}}); },
                                           {"'force.normalise'", "true or false"}));
    EXPECT_TRUE(throws_naming<scene_error>([] { parse_scene({{"force", eq11}, {"strength", eq3}}); }, {"'size'", "missing"}));
    json bad_size = radii;
    bad_size["type"] = "sieve";
    EXPECT_TRUE(throws_naming<scene_error>([&] { parse_scene({{"force", eq11}, {"strength", eq3}, {"size", bad_size}}); },
                                           {"'size.type'", "sieve"}));
    EXPECT_TRUE(throws_naming<scene_error>([] { crushprob::io::read_scene_file("/nonexistent/scene.json"); },
                                           {"/nonexistent/scene.json"}));
}
