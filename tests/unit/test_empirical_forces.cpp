// Tabulated (empirical) and callable force models.

#include <crushprob/force/callable.hpp>
#include <crushprob/force/exponential_tail.hpp>
#include <crushprob/force/tabulated.hpp>

#include <crushprob_test_support.hpp>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

using crushprob_test::throws_naming;

TEST(Tabulated, HistogramSurvivalMassAndMeanAreTheIntegralsOfThePiecewisePdf) {
    // Two bins [0,1) at 0.5 and [1,2) at 0.3, then 0.2 e^{-(f-2)}: mass 0.5 + 0.3 + 0.2 = 1.
    const crushprob::tabulated_force<double> g({0, 1, 2}, {0.5, 0.3}, 0.2, 1.0);
    EXPECT_DOUBLE_EQ(g.mass(), 1.0);
    EXPECT_DOUBLE_EQ(g.survival(0.5), 0.25 + 0.3 + 0.2);
    EXPECT_DOUBLE_EQ(g.survival(1.5), 0.15 + 0.2);
    EXPECT_DOUBLE_EQ(g.survival(3.0), 0.2 * std::exp(-1.0));
    EXPECT_DOUBLE_EQ(g.log_survival(1000.0), std::log(0.2) - 998.0);  // exact far past underflow
    EXPECT_DOUBLE_EQ(g.pdf(1.2), 0.3);
    EXPECT_DOUBLE_EQ(g.pdf(2.5), 0.2 * std::exp(-0.5));
    // mean: 0.5·½ + 0.3·1.5 + 0.2·(2 + 1) = 0.25 + 0.45 + 0.6
    EXPECT_DOUBLE_EQ(g.mean(), 1.3);
    const crushprob::tabulated_force<double> half({0, 1, 2}, {0.25, 0.15}, 0.1, 1.0);
    EXPECT_DOUBLE_EQ(half.normalised().survival(1.5), g.survival(1.5));
}

TEST(Tabulated, FromSamplesRecoversAnExponentialTail) {
    // Exponential samples of rate 2: the fitted tail rate must be near 2, and the
    // empirical survival near e^{-2x}, within counting error.
    std::mt19937_64 rng(42);
    std::exponential_distribution<double> draw(2.0);
    std::vector<double> samples(200000);
    for (auto& s : samples) s = draw(rng);
    const auto g = crushprob::tabulated_force<double>::from_samples(samples, 50, 0.05);
    EXPECT_NEAR(g.mass(), 1.0, 1e-12);
    const double tail_count = 0.05 * 200000;
    EXPECT_NEAR(g.tail_rate(), 2.0, 4 * 2.0 / std::sqrt(tail_count));
    for (double x : {0.2, 1.0, 2.0, 4.0}) {
        const double expected = std::exp(-2 * x);
        const double counting_error = std::sqrt(expected * (1 - expected) / 200000);
        EXPECT_NEAR(g.survival(x), expected, 5 * counting_error + 0.01 * expected) << x;
    }
}

TEST(Tabulated, RejectsBadInputNamingIt) {
    using T = crushprob::tabulated_force<double>;
    EXPECT_TRUE(throws_naming([] { T({0}, {}, 0.1, 1); }, {"'edges'"}));
    EXPECT_TRUE(throws_naming([] { T({0, 1, 2}, {0.5}, 0.1, 1); }, {"'densities'"}));
    EXPECT_TRUE(throws_naming([] { T({0, 2, 1}, {0.5, 0.5}, 0.1, 1); }, {"'edges[2]'"}));
    EXPECT_TRUE(throws_naming([] { T({-1, 1}, {0.5}, 0.1, 1); }, {"'edges[0]'", "-1"}));
    EXPECT_TRUE(throws_naming([] { T({0, 1}, {-0.5}, 0.1, 1); }, {"'densities[0]'"}));
    EXPECT_TRUE(throws_naming([] { T({0, 1}, {0.5}, 0.1, 0); }, {"'tail_rate'"}));
    EXPECT_TRUE(throws_naming([] { T({0, 1}, {0.0}, 0.0, 1); }, {"zero mass"}));
    const double nan = std::numeric_limits<double>::quiet_NaN();
    EXPECT_TRUE(throws_naming([&] { T({0, nan}, {0.5}, 0.1, 1); }, {"'edges[1]'"}));
    std::vector<double> few(10, 1.0);
    EXPECT_TRUE(throws_naming([&] { T::from_samples(few, 10); }, {"'samples'", "20"}));
    std::vector<double> samples(100, 1.0);
    samples[7] = nan;
    EXPECT_TRUE(throws_naming([&] { T::from_samples(samples, 10); }, {"'samples[7]'"}));
    samples[7] = 1.0;
    EXPECT_TRUE(throws_naming([&] { T::from_samples(samples, 10); }, {"distinct"}));
    EXPECT_TRUE(throws_naming([&] { T::from_samples(samples, 10, 0.9); }, {"'tail_fraction'", "0.9"}));
}

TEST(Callable, SurvivalByQuadratureMatchesTheClosedForm) {
    const crushprob::exponential_tail_force<double> exact(247, 3.77, 0);
    auto g = crushprob::make_callable_force<double>([](double f) { return 247 * std::exp(-3.77 * f); });
    for (double x : {0.0, 1.0, 5.0, 30.0}) EXPECT_NEAR(g.survival(x) / exact.survival(x), 1.0, 1e-13) << x;
    EXPECT_NEAR(g.normalised().mass(), 1.0, 1e-13);
    EXPECT_NEAR(g.mean(), 1 / 3.77, 1e-13);
}

TEST(Callable, APdfThatReturnsNaNOrNegativeValuesIsReported) {
    auto bad = crushprob::make_callable_force<double>([](double f) { return f > 1 ? -1.0 : 1.0; });
    EXPECT_TRUE(throws_naming<crushprob::computation_error>([&] { bad.survival(0.0); }, {"user pdf", "-1"}));
    auto conditional = crushprob::make_callable_conditional_force<double>([](double f, double i) { return std::exp(-f * (1 + i)); });
    EXPECT_NEAR(conditional.survival(0.0, 1.0), 0.5, 1e-13);
    EXPECT_TRUE(throws_naming([&] { conditional.survival(0.0, 2.0); }, {"'radius_index'", "2"}));
}
