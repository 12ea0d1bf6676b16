// The Kronrod rules of core/gauss_kronrod.hpp against the same rules formed in
// 50 digits: the orders Boost tabulates and those it computes at first use
// (11, 13, 17, 19: Eq. 13's shared-node path), which in double came out up to
// 17 ulp off until they were formed in long double and rounded.

#include <crushprob/core/gauss_kronrod.hpp>

#include <boost/multiprecision/cpp_bin_float.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace {

using reference_real = boost::multiprecision::cpp_bin_float_50;

/// The largest error of the double rule's nodes (absolute: they lie in [−1, 1])
/// and weights (relative), in units of ε.
template <unsigned N>
double worst_error_in_epsilon() {
    const auto& rule = crushprob::detail::kronrod_rule<double, N>::get();
    const auto& reference = crushprob::detail::kronrod_rule<reference_real, N>::get();
    double worst = 0;
    auto relative = [](double value, const reference_real& exact) {
        return exact == 0 ? std::abs(value) : std::abs(static_cast<double>((reference_real(value) - exact) / exact));
    };
    for (unsigned i = 0; i < N; ++i) {
        worst = std::max(worst, std::abs(static_cast<double>(reference_real(rule.node[i]) - reference.node[i])));
        worst = std::max(worst, relative(rule.kronrod[i], reference.kronrod[i]));
        worst = std::max(worst, relative(rule.gauss[i], reference.gauss[i]));
    }
    return worst / std::numeric_limits<double>::epsilon();
}

/// ∫_{−1}^{1} x^k dx by the rule, against 2/(k+1) for even k: the Gauss rule of
/// order (N−1)/2 is exact to degree N − 2, the Kronrod rule to 3(N−1)/2 + 1.
template <unsigned N>
void expect_exact_degrees() {
    const auto& rule = crushprob::detail::kronrod_rule<reference_real, N>::get();
    const unsigned gauss_degree = N - 2, kronrod_degree = 3 * (N - 1) / 2 + 1;
    for (unsigned k = 0; k <= kronrod_degree; k += 2) {
        reference_real k_sum = 0, g_sum = 0;
        for (unsigned i = 0; i < N; ++i) {
            const reference_real p = pow(rule.node[i], k);
            k_sum += rule.kronrod[i] * p;
            g_sum += rule.gauss[i] * p;
        }
        const reference_real exact = reference_real(2) / (k + 1);
        EXPECT_LT(static_cast<double>(abs(k_sum - exact)), 1e-40) << "N = " << N << ", Kronrod, degree " << k;
        if (k <= gauss_degree) {
            EXPECT_LT(static_cast<double>(abs(g_sum - exact)), 1e-40) << "N = " << N << ", Gauss, degree " << k;
        }
    }
}

TEST(KronrodRule, DoubleRulesAreWithinAnUlpOfFiftyDigitsForEveryOrderInUse) {
    EXPECT_LE(worst_error_in_epsilon<11>(), 1.0);
    EXPECT_LE(worst_error_in_epsilon<13>(), 1.0);
    EXPECT_LE(worst_error_in_epsilon<15>(), 1.0);
    EXPECT_LE(worst_error_in_epsilon<17>(), 1.0);
    EXPECT_LE(worst_error_in_epsilon<19>(), 1.0);
    EXPECT_LE(worst_error_in_epsilon<21>(), 1.0);
    EXPECT_LE(worst_error_in_epsilon<31>(), 1.0);
}

TEST(KronrodRule, FiftyDigitRulesIntegrateTheirDegreesExactly) {
    expect_exact_degrees<11>();
    expect_exact_degrees<13>();
    expect_exact_degrees<17>();
    expect_exact_degrees<19>();
    expect_exact_degrees<21>();
}

}  // namespace
