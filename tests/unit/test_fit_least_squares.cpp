// The Levenberg–Marquardt engine: exact answers of a linear model, recovery of
// a nonlinear model from noisy data, and failures that are reported as such.

#include <crushprob/fit/least_squares.hpp>

#include <crushprob_test_support.hpp>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

using crushprob_test::throws_naming;

namespace {

struct line_data {
    std::vector<double> x, y;
    double sigma = 0.5;
};

line_data noisy_line(double intercept, double slope, std::uint64_t seed) {
    line_data data;
    std::mt19937_64 engine(seed);
    std::normal_distribution<double> noise(0, data.sigma);
    for (int i = 0; i < 40; ++i) {
        data.x.push_back(0.25 * i);
        data.y.push_back(intercept + slope * data.x.back() + noise(engine));
    }
    return data;
}

}  // namespace

TEST(LeastSquares, LinearModelMatchesTheNormalEquations) {
    const line_data data = noisy_line(1.5, -0.7, 11);
    auto residuals = [&](const Eigen::VectorXd& p, Eigen::VectorXd& r) {
        r.resize(static_cast<Eigen::Index>(data.x.size()));
        for (std::size_t i = 0; i < data.x.size(); ++i)
            r[static_cast<Eigen::Index>(i)] = (data.y[i] - p[0] - p[1] * data.x[i]) / data.sigma;
    };
    crushprob::least_squares_options options;
    options.scaling = crushprob::covariance_scaling::none;
    const auto fit = crushprob::fit_least_squares(residuals, Eigen::Vector2d(0, 0), options);
    ASSERT_TRUE(fit.converged()) << fit.message;

    Eigen::MatrixXd design(static_cast<Eigen::Index>(data.x.size()), 2);
    Eigen::VectorXd y(static_cast<Eigen::Index>(data.x.size()));
    for (std::size_t i = 0; i < data.x.size(); ++i) {
        design(static_cast<Eigen::Index>(i), 0) = 1 / data.sigma;
        design(static_cast<Eigen::Index>(i), 1) = data.x[i] / data.sigma;
        y[static_cast<Eigen::Index>(i)] = data.y[i] / data.sigma;
    }
    const Eigen::Matrix2d normal = design.transpose() * design;
    const Eigen::Vector2d exact = normal.ldlt().solve(design.transpose() * y);
    const Eigen::Matrix2d exact_covariance = normal.inverse();
    EXPECT_NEAR(fit.parameters[0], exact[0], 1e-9);
    EXPECT_NEAR(fit.parameters[1], exact[1], 1e-9);
    EXPECT_NEAR(fit.covariance(0, 0), exact_covariance(0, 0), 1e-8 * exact_covariance(0, 0));
    EXPECT_NEAR(fit.covariance(0, 1), exact_covariance(0, 1), 1e-8 * std::abs(exact_covariance(0, 1)));
    EXPECT_EQ(fit.degrees_of_freedom, 38u);
    EXPECT_GT(fit.p_value, 0.0);
    EXPECT_LT(fit.p_value, 1.0);
}

TEST(LeastSquares, ScalesTheCovarianceByReducedChiSquaredOnRequest) {
    const line_data data = noisy_line(1.5, -0.7, 12);
    auto residuals = [&](const Eigen::VectorXd& p, Eigen::VectorXd& r) {
        r.resize(static_cast<Eigen::Index>(data.x.size()));
        for (std::size_t i = 0; i < data.x.size(); ++i)
            r[static_cast<Eigen::Index>(i)] = (data.y[i] - p[0] - p[1] * data.x[i]);  // σ unknown: unit weights
    };
    crushprob::least_squares_options options;
    options.scaling = crushprob::covariance_scaling::none;
    const auto raw = crushprob::fit_least_squares(residuals, Eigen::Vector2d(0, 0), options);
    options.scaling = crushprob::covariance_scaling::reduced_chi_squared;
    const auto scaled = crushprob::fit_least_squares(residuals, Eigen::Vector2d(0, 0), options);
    ASSERT_TRUE(raw.converged() && scaled.converged());
    EXPECT_NEAR(scaled.covariance(1, 1), raw.covariance(1, 1) * raw.reduced_chi_squared, 1e-12);
    // With unit weights the scaled error estimates the true σ = 0.5 error.
    EXPECT_NEAR(std::sqrt(scaled.reduced_chi_squared), 0.5, 0.15);
}

TEST(LeastSquares, RecoversAnExponentialDecayWithinThreeStandardErrors) {
    const double amplitude = 3.0, rate = 1.3, sigma = 0.02;
    std::mt19937_64 engine(5);
    std::normal_distribution<double> noise(0, sigma);
    std::vector<double> t, y;
    for (int i = 0; i < 60; ++i) {
        t.push_back(0.05 * i);
        y.push_back(amplitude * std::exp(-rate * t.back()) + noise(engine));
    }
    auto residuals = [&](const Eigen::VectorXd& p, Eigen::VectorXd& r) {
        r.resize(static_cast<Eigen::Index>(t.size()));
        for (std::size_t i = 0; i < t.size(); ++i)
            r[static_cast<Eigen::Index>(i)] = (y[i] - p[0] * std::exp(-p[1] * t[i])) / sigma;
    };
    const auto fit = crushprob::fit_least_squares(residuals, Eigen::Vector2d(1, 5));
    ASSERT_TRUE(fit.converged()) << fit.message;
    EXPECT_LT(std::abs(fit.parameters[0] - amplitude), 3 * fit.standard_errors[0]);
    EXPECT_LT(std::abs(fit.parameters[1] - rate), 3 * fit.standard_errors[1]);
}

TEST(LeastSquares, AFitOutOfIterationsIsAFailureWithoutParameters) {
    // Rosenbrock's valley from the far side: three iterations cannot reach (1, 1).
    auto residuals = [](const Eigen::VectorXd& p, Eigen::VectorXd& r) {
        r.resize(2);
        r << 10 * (p[1] - p[0] * p[0]), 1 - p[0];
    };
    crushprob::least_squares_options options;
    options.max_iterations = 3;
    const auto fit = crushprob::fit_least_squares(residuals, Eigen::Vector2d(-1.2, 1), options);
    EXPECT_FALSE(fit.converged());
    EXPECT_EQ(fit.status, crushprob::fit_status::iteration_limit);
    EXPECT_EQ(fit.parameters.size(), 0);
    EXPECT_EQ(fit.covariance.size(), 0);
    EXPECT_EQ(fit.last_iterate.size(), 2);
    EXPECT_TRUE(throws_naming<crushprob::fit_failed>([&] { fit.require_converged("rosenbrock"); },
                                                     {"rosenbrock", "iteration limit"}));
    // Given room, the same problem converges to the known minimum.
    const auto full = crushprob::fit_least_squares(residuals, Eigen::Vector2d(-1.2, 1));
    ASSERT_TRUE(full.converged()) << full.message;
    EXPECT_NEAR(full.parameters[0], 1, 1e-7);
    EXPECT_NEAR(full.parameters[1], 1, 1e-7);
}

TEST(LeastSquares, ReportsNonFiniteStartsAndUndeterminedParameters) {
    auto undefined = [](const Eigen::VectorXd& p, Eigen::VectorXd& r) {
        r.resize(3);
        r.setConstant(std::log(p[0]));
    };
    const auto at_nan = crushprob::fit_least_squares(undefined, Eigen::VectorXd::Constant(1, -1.0));
    EXPECT_EQ(at_nan.status, crushprob::fit_status::non_finite_start);
    EXPECT_FALSE(at_nan.converged());

    // Only p0 + p1 enters: the data cannot separate them.
    auto degenerate = [](const Eigen::VectorXd& p, Eigen::VectorXd& r) {
        r.resize(4);
        for (int i = 0; i < 4; ++i) r[i] = (p[0] + p[1]) * i - 2.0 * i;
    };
    const auto sum_only = crushprob::fit_least_squares(degenerate, Eigen::Vector2d(0, 0));
    EXPECT_EQ(sum_only.status, crushprob::fit_status::rank_deficient) << sum_only.message;
    EXPECT_EQ(sum_only.parameters.size(), 0);
}

TEST(LeastSquares, AStepIntoAForbiddenRegionIsRejectedNotTaken) {
    // The minimum of (√p − 2)² + (√p − 2.2)² lies at p = 4.41; √ of a negative trial step is NaN.
    auto residuals = [](const Eigen::VectorXd& p, Eigen::VectorXd& r) {
        r.resize(2);
        r << std::sqrt(p[0]) - 2, std::sqrt(p[0]) - 2.2;
    };
    const auto fit = crushprob::fit_least_squares(residuals, Eigen::VectorXd::Constant(1, 0.01));
    ASSERT_TRUE(fit.converged()) << fit.message;
    EXPECT_NEAR(fit.parameters[0], 4.41, 1e-8);
}

TEST(LeastSquares, RejectsTooFewResiduals) {
    auto one = [](const Eigen::VectorXd& p, Eigen::VectorXd& r) {
        r.resize(1);
        r[0] = p[0] + p[1];
    };
    EXPECT_TRUE(throws_naming<crushprob::invalid_parameter>(
        [&] { crushprob::fit_least_squares(one, Eigen::Vector2d(0, 0)); }, {"residuals", "1"}));
}
