// Weibull maximum likelihood: recovery of shape and scale, coverage of the
// confidence intervals over repetitions, the goodness-of-fit statistic, and
// rejected input.

#include <crushprob/fit/weibull_fit.hpp>
#include <crushprob/probability.hpp>
#include <crushprob/force/exponential_tail.hpp>

#include <crushprob_test_support.hpp>

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <vector>

using crushprob_test::throws_naming;

namespace {

const double true_shape = 5.0;
const double true_scale = 400.0;  // N

std::vector<double> weibull_sample(std::size_t count, std::uint64_t seed, double shape = true_shape,
                                   double scale = true_scale) {
    std::mt19937_64 engine(seed);
    std::weibull_distribution<double> draw(shape, scale);
    std::vector<double> x(count);
    for (double& v : x) v = draw(engine);
    return x;
}

}  // namespace

TEST(WeibullFit, RecoversShapeAndScaleWithinTheirIntervals) {
    const auto fit = crushprob::fit_weibull(weibull_sample(2000, 1));
    EXPECT_TRUE(fit.shape_wald.contains(true_shape)) << fit.shape;
    EXPECT_TRUE(fit.scale_wald.contains(true_scale)) << fit.scale;
    EXPECT_TRUE(fit.shape_likelihood_ratio.contains(true_shape));
    EXPECT_TRUE(fit.scale_likelihood_ratio.contains(true_scale));
    EXPECT_LT(std::abs(fit.shape - true_shape), 3 * fit.shape_standard_error);
    EXPECT_LT(std::abs(fit.scale - true_scale), 3 * fit.scale_standard_error);
    // Large-sample errors: SE(m) ≈ 0.78 m/√n, SE(s0) ≈ 1.05 s0/(m √n).
    EXPECT_NEAR(fit.shape_standard_error, 0.78 * true_shape / std::sqrt(2000.0), 0.01);
    EXPECT_NEAR(fit.scale_standard_error, 1.053 * true_scale / (true_shape * std::sqrt(2000.0)), 0.2);
    // At n = 2000 the two interval constructions agree closely.
    EXPECT_NEAR(fit.shape_likelihood_ratio.lower, fit.shape_wald.lower, 0.02);
    EXPECT_NEAR(fit.scale_likelihood_ratio.upper, fit.scale_wald.upper, 0.5);
    EXPECT_EQ(fit.model.shape(), fit.shape);
    EXPECT_EQ(fit.model.scale(), fit.scale);
}

TEST(WeibullFit, TheScoreVanishesAtTheEstimate) {
    const auto x = weibull_sample(500, 2, 2.5, 150.0);
    const auto fit = crushprob::fit_weibull(x);
    double sum_log = 0, sum_power = 0, sum_power_log = 0;
    for (double v : x) {
        const double p = std::pow(v, fit.shape);
        sum_log += std::log(v);
        sum_power += p;
        sum_power_log += p * std::log(v);
    }
    const double n = static_cast<double>(x.size());
    EXPECT_NEAR(1 / fit.shape + sum_log / n - sum_power_log / sum_power, 0.0, 1e-10);
    EXPECT_NEAR(std::pow(sum_power / n, 1 / fit.shape), fit.scale, 1e-9 * fit.scale);
}

TEST(WeibullFit, IntervalsCoverTheTruthInMostRepetitions) {
    const int repetitions = 50;
    int shape_wald = 0, scale_wald = 0, shape_lr = 0, scale_lr = 0;
    for (int r = 0; r < repetitions; ++r) {
        const auto fit = crushprob::fit_weibull(weibull_sample(2000, 100 + static_cast<std::uint64_t>(r)));
        shape_wald += fit.shape_wald.contains(true_shape);
        scale_wald += fit.scale_wald.contains(true_scale);
        shape_lr += fit.shape_likelihood_ratio.contains(true_shape);
        scale_lr += fit.scale_likelihood_ratio.contains(true_scale);
    }
    std::printf("95%% interval coverage over %d repetitions: shape Wald %d, LR %d; scale Wald %d, LR %d\n", repetitions,
                shape_wald, shape_lr, scale_wald, scale_lr);
    RecordProperty("shape_wald_coverage", shape_wald);
    RecordProperty("scale_wald_coverage", scale_wald);
    const int at_least = 43;  // 85 % of 50; a binomial(50, 0.95) falls below this with probability ≈ 0.1 %
    EXPECT_GE(shape_wald, at_least);
    EXPECT_GE(scale_wald, at_least);
    EXPECT_GE(shape_lr, at_least);
    EXPECT_GE(scale_lr, at_least);
}

TEST(WeibullFit, AndersonDarlingAcceptsWeibullDataAndRejectsAMixture) {
    const auto good = crushprob::fit_weibull(weibull_sample(2000, 3));
    EXPECT_GT(good.anderson_darling_p_value, 0.01);
    EXPECT_NEAR(good.anderson_darling_modified, good.anderson_darling * (1 + 0.2 / std::sqrt(2000.0)), 1e-12);
    EXPECT_GT(good.kolmogorov_smirnov, 0);
    EXPECT_LT(good.kolmogorov_smirnov, 0.05);

    // Two populations of grains (weak and strong) are not one Weibull.
    auto mixture = weibull_sample(1000, 4, 8.0, 200.0);
    const auto strong = weibull_sample(1000, 5, 8.0, 500.0);
    mixture.insert(mixture.end(), strong.begin(), strong.end());
    crushprob::weibull_fit_options options;
    options.bootstrap_replicates = 99;
    const auto bad = crushprob::fit_weibull(mixture, options);
    EXPECT_LE(bad.anderson_darling_p_value, 0.01);
    EXPECT_TRUE(bad.anderson_darling_p_is_bound);
    EXPECT_NEAR(bad.bootstrap_p_value, 0.01, 1e-12);  // no replicate reaches it: 1/(99 + 1)
}

TEST(WeibullFit, BootstrapPValueAgreesWithTheTableForWeibullData) {
    crushprob::weibull_fit_options options;
    options.bootstrap_replicates = 200;
    const auto fit = crushprob::fit_weibull(weibull_sample(200, 6), options);
    ASSERT_FALSE(std::isnan(fit.bootstrap_p_value));
    if (!fit.anderson_darling_p_is_bound) EXPECT_NEAR(fit.bootstrap_p_value, fit.anderson_darling_p_value, 0.1);
    else EXPECT_GT(fit.bootstrap_p_value, 0.15);
}

TEST(WeibullFit, FittedModelPlugsIntoAScene) {
    const auto fit = crushprob::fit_weibull(weibull_sample(300, 7));
    const crushprob::exponential_tail_force<double> tail(247, 3.77, 0);
    const auto p = crushprob::crush_probability(crushprob::make_scene(tail, fit.model), 60.0);
    EXPECT_GT(p.value, 0);
    EXPECT_LT(p.value, 1);
}

TEST(WeibullFit, RejectsBadSamplesByName) {
    using crushprob::fit_weibull;
    const double nan = std::numeric_limits<double>::quiet_NaN();
    EXPECT_TRUE(throws_naming<crushprob::invalid_parameter>([] { fit_weibull({}); }, {"strengths", "0"}));
    EXPECT_TRUE(throws_naming<crushprob::invalid_parameter>([] { fit_weibull({1.0, 2.0}); }, {"strengths", "at least 3"}));
    EXPECT_TRUE(throws_naming<crushprob::invalid_parameter>([&] { fit_weibull({1.0, nan, 2.0}); }, {"strengths", "sample 1", "nan"}));
    EXPECT_TRUE(throws_naming<crushprob::invalid_parameter>([] { fit_weibull({1.0, -3.0, 2.0}); }, {"strengths", "-3"}));
    EXPECT_TRUE(throws_naming<crushprob::invalid_parameter>([] { fit_weibull({1.0, 0.0, 2.0}); }, {"strengths", "0"}));
    EXPECT_TRUE(throws_naming<crushprob::invalid_parameter>([] { fit_weibull({5.0, 5.0, 5.0}); }, {"strengths", "equal"}));
    crushprob::weibull_fit_options options;
    options.confidence_level = 1.5;
    EXPECT_TRUE(throws_naming<crushprob::invalid_parameter>([&] { fit_weibull({1.0, 2.0, 3.0}, options); },
                                                            {"confidence_level", "1.5"}));
}
