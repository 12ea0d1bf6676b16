// The double erfcx of core/erfcx.hpp and the erfc built on it, against
// exp(x²) erfc(x) in 50 digits: over the table's range with its interval edges,
// the asymptotic series beyond it, and the special values.

#include <crushprob/core/erfcx.hpp>
#include <crushprob/core/special_functions.hpp>

#include <crushprob_test_support.hpp>

#include <boost/math/special_functions/erf.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

namespace {

using crushprob_test::reference_real;
constexpr double eps = std::numeric_limits<double>::epsilon();

reference_real reference_erfcx(double x) {
    const reference_real r(x);
    return exp(r * r) * boost::math::erfc(r);
}

/// x over [0, upper): an even grid, each interval edge of the table and the
/// doubles either side of it.
std::vector<double> table_points() {
    std::vector<double> xs;
    for (int k = 0; k < 20000; ++k) xs.push_back(crushprob::detail::erfcx_table::x_end * k / 20000 + 1e-5 * (k % 7));
    const double t_low = 4 / (4 + crushprob::detail::erfcx_table::x_end);
    for (int k = 0; k <= crushprob::detail::erfcx_table::intervals; ++k) {
        const double t = t_low + (1 - t_low) * k / crushprob::detail::erfcx_table::intervals;
        double x = 4 / t - 4;
        if (x < 0) x = 0;
        for (int step = 0; step < 4; ++step) {
            xs.push_back(x);
            xs.push_back(std::nextafter(x, 0.0));
            x = std::nextafter(x, 100.0);
        }
    }
    return xs;
}

}  // namespace

TEST(Erfcx, IsWithinOneEpsilonOfFiftyDigitsOverTheTable) {
    double worst = 0, worst_x = 0;
    std::size_t k = 0;
    for (double x : table_points()) {
        if (!crushprob_test::in_sanitizer_sample(k++)) continue;
        const double error = crushprob_test::relative_difference(crushprob::detail::erfcx_nonnegative(x), reference_erfcx(x));
        if (error > worst) {
            worst = error;
            worst_x = x;
        }
    }
    EXPECT_LE(worst, 1.0 * eps) << "at x = " << worst_x;
}

TEST(Erfcx, AsymptoticSeriesIsWithinTwoEpsilonBeyondTheTable) {
    double worst = 0, worst_x = 0;
    for (int k = 0; k <= 2000; ++k) {
        const double x = crushprob::detail::erfcx_table::x_end * std::pow(40.0, k / 2000.0);
        const double error = crushprob_test::relative_difference(crushprob::detail::erfcx_nonnegative(x), reference_erfcx(x));
        if (error > worst) {
            worst = error;
            worst_x = x;
        }
    }
    EXPECT_LE(worst, 2.0 * eps) << "at x = " << worst_x;
    // Where x² overflows the series is its leading term, 1/(x√π), still exact to ε.
    const double huge = 1e200;
    EXPECT_NEAR(crushprob::detail::erfcx_nonnegative(huge) * huge * boost::math::constants::root_pi<double>(), 1.0, 2 * eps);
}

TEST(Erfcx, TheScaledErfcOfARootInLongDoubleIsWithinAFewEpsilonEitherSideOfTheSeries) {
    // scaled_erfc_of_root<long double> takes exp·erfc below √y = 26 and the
    // asymptotic series (erfcx_asymptotic_sum, shared with double) above.
    constexpr long double long_eps = std::numeric_limits<long double>::epsilon();
    long double worst_below = 0, worst_above = 0;
    for (int k = 0; k <= 400; ++k) {
        const long double y = 1 + 1e5L * std::pow(1e-5L, 1 - k / 400.0L);  // 1 … 1e5, √y to 316
        const long double value = crushprob::detail::scaled_erfc_of_root<long double>(y);
        const reference_real r(y);
        const reference_real reference = exp(r) * boost::math::erfc(sqrt(r));
        const long double error = static_cast<long double>(abs((reference_real(value) - reference) / reference));
        long double& worst = y < 676 ? worst_below : worst_above;
        worst = std::max(worst, error);
    }
    std::printf("worst relative error below √y = 26: %.3Lg ε, above: %.3Lg ε (long double ε)\n",
                worst_below / long_eps, worst_above / long_eps);
    // Below, a² rounded in long double had cost ε a² (249ε at y = 580) until its
    // rounding was recovered by an FMA.
    EXPECT_LE(worst_above, 4 * long_eps);
    EXPECT_LE(worst_below, 8 * long_eps);
}

TEST(Erfcx, SpecialValues) {
    EXPECT_NEAR(crushprob::detail::erfcx_nonnegative(0.0), 1.0, eps);
    EXPECT_EQ(crushprob::detail::erfcx_nonnegative(std::numeric_limits<double>::infinity()), 0.0);
    EXPECT_TRUE(std::isnan(crushprob::detail::erfcx_nonnegative(std::numeric_limits<double>::quiet_NaN())));
    EXPECT_TRUE(std::isnan(crushprob::detail::erfc_by_erfcx(std::numeric_limits<double>::quiet_NaN())));
    EXPECT_EQ(crushprob::detail::erfc_by_erfcx(std::numeric_limits<double>::infinity()), 0.0);
    EXPECT_EQ(crushprob::detail::erfc_by_erfcx(-std::numeric_limits<double>::infinity()), 2.0);
}

TEST(Erfcx, ExactSquareIsTheSquareToTwiceTheWorkingPrecision) {
    for (double x : {1.25, 1.0 / 3, boost::math::constants::pi<double>(), 25.999999999999996, 1e-3 + 1.0 / 7, 12345.678901234567}) {
        const crushprob::detail::exact_square square(x);
        const reference_real exact = reference_real(x) * reference_real(x);
        EXPECT_LE(std::abs(square.high - x * x), 2 * eps * x * x) << x;
        const double error = static_cast<double>(abs((reference_real(square.high) + square.low - exact) / exact));
        EXPECT_LE(error, 4 * eps * eps) << x;
    }
}

// e^{−high} (1 − low) erfcx(|x|): the exponential, the product and erfcx each
// round once, so a few ε; the C library's erfc is within one.
TEST(ErfcByErfcx, IsWithinThreeEpsilonOfFiftyDigits) {
    double worst = 0, worst_x = 0;
    for (int k = 0; k <= 30000; ++k) {
        if (!crushprob_test::in_sanitizer_sample(std::size_t(k))) continue;
        const double x = -6 + 32.0 * k / 30000 + 1e-6 * (k % 11);
        const double error =
            crushprob_test::relative_difference(crushprob::detail::erfc_by_erfcx(x), boost::math::erfc(reference_real(x)));
        if (error > worst) {
            worst = error;
            worst_x = x;
        }
    }
    EXPECT_LE(worst, 3.0 * eps) << "at x = " << worst_x;
}

// The double path of scaled_erfc_of_root takes the root of a long double y: its
// rounding is taken back, so the result is erfcx(√y) for the y given, not for
// √y rounded (which at √y = 20 would be off by up to 2a² ε/2 ≈ 400 ε). A double
// y (Eq. 15's pieces at loose tolerances) takes the same correction with the gap
// y − a² formed in double, which equals the long double one.
TEST(ScaledErfcOfRoot, DoublePathTakesBackTheRoundingOfTheRoot) {
    using W = crushprob::detail::working_precision_t<double>;
    struct worst_error {
        double error = 0, y = 0;
        void take(double e, double at) {
            if (e > error) {
                error = e;
                y = at;
            }
        }
    } of_working, of_double;
    for (int k = 1; k <= 3000; ++k) {
        const W y = W(900) * k / 3000 + W(1) / 3;
        const reference_real exact = exp(reference_real(y)) * boost::math::erfc(sqrt(reference_real(y)));
        of_working.take(crushprob_test::relative_difference(crushprob::detail::scaled_erfc_of_root<double>(y), exact),
                        static_cast<double>(y));
        const double y_double = 900.0 * k / 3000 + 1.0 / 3;
        const reference_real exact_double =
            exp(reference_real(y_double)) * boost::math::erfc(sqrt(reference_real(y_double)));
        of_double.take(
            crushprob_test::relative_difference(crushprob::detail::scaled_erfc_of_root<double>(y_double), exact_double),
            y_double);
        const double a = std::sqrt(y_double);
        EXPECT_EQ(crushprob::detail::square_root_gap(y_double, a),
                  crushprob::detail::square_root_gap(static_cast<long double>(y_double), a))
            << y_double;
    }
    EXPECT_LE(of_working.error, 3.0 * eps) << "long double y, at y = " << of_working.y;
    EXPECT_LE(of_double.error, 3.0 * eps) << "double y, at y = " << of_double.y;
}
