// Force models against facts evaluated independently (shared/paper/NOTES.md),
// against their own pdfs integrated at 50 digits, and double against 50 digits.

#include <crushprob/force/exponential_tail.hpp>
#include <crushprob/force/power_exponential.hpp>
#include <crushprob/force/two_regime.hpp>
#include <crushprob/paper.hpp>

#include <crushprob_test_support.hpp>

#include <boost/math/quadrature/exp_sinh.hpp>
#include <boost/math/quadrature/gauss_kronrod.hpp>
#include <boost/math/quadrature/tanh_sinh.hpp>

#include <limits>
#include <vector>

using crushprob_test::log_difference;
using crushprob_test::in_sanitizer_sample;
using crushprob_test::reference_real;
using crushprob_test::relative_difference;
using crushprob_test::throws_naming;

namespace {

// The paper's printed models (crushprob/paper.hpp; test_paper checks their constants).
template <class Real>
crushprob::power_exponential_force<Real> eq1() { return crushprob::paper::eq1_force<Real>(); }
template <class Real>
crushprob::exponential_tail_force<Real> eq2() { return crushprob::paper::eq2_force<Real>(); }
template <class Real>
crushprob::two_regime_force<Real> eq11() { return crushprob::paper::eq11_force<Real>(); }

// The double model's own binary parameters at 50 digits, for comparisons of double against
// 50-digit arithmetic (the factories' 50-digit models hold the printed decimals instead, which
// differ from the doubles in the 17th digit).
crushprob::power_exponential_force<reference_real> at_reference(const crushprob::power_exponential_force<double>& g) {
    return {reference_real(g.a()), reference_real(g.b()), reference_real(g.c()), reference_real(g.d())};
}
crushprob::exponential_tail_force<reference_real> at_reference(const crushprob::exponential_tail_force<double>& g) {
    return {reference_real(g.alpha()), reference_real(g.beta()), reference_real(g.domain_lower())};
}
crushprob::two_regime_force<reference_real> at_reference(const crushprob::two_regime_force<double>& g) {
    return {reference_real(g.A1()), reference_real(g.mu()),        reference_real(g.sigma()),  reference_real(g.A2()),
            reference_real(g.B2()), reference_real(g.theta_deg()), reference_real(g.u_break())};
}

const double not_a_number = std::numeric_limits<double>::quiet_NaN();
const double infinity = std::numeric_limits<double>::infinity();

std::vector<double> log_grid(double lo, double hi, int n) {
    std::vector<double> out;
    for (int k = 0; k < n; ++k) out.push_back(lo * std::pow(hi / lo, double(k) / (n - 1)));
    return out;
}

// ∫_x^∞ pdf at 50 digits, split at `cut` when it lies above x. The finite piece
// is mapped onto [0, 2]: on [a, b] with b − a < 2, Boost's tanh_sinh forms its
// smallest end-point offset as min_value/diff·diff, which cpp_bin_float_50 (no
// subnormals) can flush to zero, failing an assertion where NDEBUG is not set.
template <class Pdf>
reference_real integral_above(Pdf pdf, const reference_real& x, const reference_real& cut = -1) {
    boost::math::quadrature::exp_sinh<reference_real> tail;
    boost::math::quadrature::tanh_sinh<reference_real> finite;
    const reference_real tol("1e-35");
    if (cut > x)
        return finite.integrate([&, h = (cut - x) / 2](reference_real t) { return h * pdf(x + h * t); },
                                reference_real(0), reference_real(2), tol) +
               tail.integrate([&](reference_real t) { return pdf(t + cut); }, tol);
    return tail.integrate([&](reference_real t) { return pdf(t + x); }, tol);
}

}  // namespace

TEST(PowerExponential, PrintedEq1HasTheMassAndMeanFoundIndependently) {
    const auto g = eq1<double>();
    EXPECT_NEAR(g.mass(), 0.399790, 5e-7);
    EXPECT_NEAR(g.mean(), 1.0151, 5e-5);
    EXPECT_NEAR(g.normalised().mass(), 1.0, 1e-14);
    EXPECT_NEAR(g.normalised().mean(), g.mean(), 1e-13);
}

TEST(PowerExponential, SurvivalEqualsTheIntegralOfThePdfAt50Digits) {
    const auto g = eq1<reference_real>();
    for (double x : {0.0, 0.5, 1.0, 3.0, 10.0, 40.0}) {
        const reference_real numeric = integral_above([&](const reference_real& f) { return g.pdf(f); }, reference_real(x));
        EXPECT_LT(static_cast<double>(abs(g.survival(reference_real(x)) / numeric - 1)), 1e-30) << "x = " << x;
    }
    const reference_real mean_numeric =
        integral_above([&](const reference_real& f) { return f * g.pdf(f); }, reference_real(0)) / g.mass();
    EXPECT_LT(static_cast<double>(abs(g.mean() / mean_numeric - 1)), 1e-30);
}

TEST(PowerExponential, DoubleMatches50DigitsDeepIntoTheTail) {
    const auto g = eq1<double>();
    const auto ref = at_reference(g);
    for (double x : log_grid(1e-3, 1e6, 120)) {
        const reference_real log_s = ref.log_survival(reference_real(x));
        // ln g sums terms as large as d = 54, so a few ε·54 of absolute error is rounding.
        EXPECT_LT(log_difference(g.log_survival(x), log_s), 1e-14) << "x = " << x;
        if (log_s > -700) {
            EXPECT_LT(relative_difference(g.survival(x), exp(log_s)), 1e-12) << "x = " << x;
        }
        EXPECT_LT(log_difference(g.log_pdf(x), ref.log_pdf(reference_real(x))), 1e-14) << "x = " << x;
    }
}

TEST(PowerExponential, PureExponentialCaseIsExact) {
    const crushprob::power_exponential_force<double> g(0.0, 0.0, 2.0, 0.0);
    EXPECT_DOUBLE_EQ(g.pdf(0.0), 1.0);
    EXPECT_NEAR(g.survival(1.5), std::exp(-3.0) / 2, 1e-16);
    EXPECT_NEAR(g.mean(), 0.5, 1e-15);
}

TEST(PowerExponential, RejectsBadParametersNamingThem) {
    using G = crushprob::power_exponential_force<double>;
    EXPECT_TRUE(throws_naming([] { (void)G(-1, 53, 15, 54); }, {"'a'", "-1"}));
    EXPECT_TRUE(throws_naming([] { (void)G(not_a_number, 53, 15, 54); }, {"'a'", "nan"}));
    EXPECT_TRUE(throws_naming([] { (void)G(2.6, -0.5, 15, 54); }, {"'b'", "-0.5"}));
    EXPECT_TRUE(throws_naming([] { (void)G(2.6, infinity, 15, 54); }, {"'b'", "inf"}));
    EXPECT_TRUE(throws_naming([] { (void)G(2.6, 53, 0, 54); }, {"'c'", "0"}));
    EXPECT_TRUE(throws_naming([] { (void)G(2.6, 53, 15, not_a_number); }, {"'d'"}));
    EXPECT_TRUE(throws_naming([] { (void)G(2.6, 53, 15, -infinity); }, {"'d'"}));
    // Found by fuzz_scene_file: ln Γ(b+1) overflows, and Boost.Math threw its
    // overflow_error from the survival.
    EXPECT_TRUE(throws_naming([] { (void)G(4.6, 2.91e307, 47, 54); }, {"'b'", "2.91e+307"}));
    EXPECT_TRUE(throws_naming([] { (void)G(4.6, 3e305, 47, 54); }, {"'b'", "3e+305"}));
    EXPECT_NO_THROW((void)G(4.6, 2.5e305, 47, 54).log_survival(0.0));
}

TEST(ExponentialTail, PrintedEq2HasTailMassFoundIndependently) {
    const auto g = eq2<double>();
    EXPECT_NEAR(g.mass(), 0.0348, 5e-5);
    EXPECT_NEAR(g.survival(2.0), 247 / 3.77 * std::exp(-7.54), 1e-15);
    EXPECT_NEAR(g.mean(), 2 + 1 / 3.77, 1e-15);
    EXPECT_NEAR(g.normalised().mass(), 1.0, 1e-14);
    EXPECT_EQ(g.domain_lower(), 2.0);
    const auto ref = at_reference(g);
    std::size_t k = 0;
    for (double x : log_grid(1e-2, 1e7, 50)) {
        EXPECT_LT(log_difference(g.log_survival(x), ref.log_survival(reference_real(x))), 1e-15) << x;
        // The 50-digit quadrature is the cost; the double check above runs at every x.
        if (!in_sanitizer_sample(k++)) continue;
        const reference_real numeric = integral_above([&](const reference_real& f) { return ref.pdf(f); }, reference_real(x));
        if (x < 1e4) {
            EXPECT_LT(static_cast<double>(abs(ref.survival(reference_real(x)) / numeric - 1)), 1e-30) << x;
        }
    }
}

TEST(ExponentialTail, RejectsBadParametersNamingThem) {
    using G = crushprob::exponential_tail_force<double>;
    EXPECT_TRUE(throws_naming([] { (void)G(0, 3.77, 2); }, {"'alpha'"}));
    EXPECT_TRUE(throws_naming([] { (void)G(247, -3.77, 2); }, {"'beta'", "-3.77"}));
    EXPECT_TRUE(throws_naming([] { (void)G(247, not_a_number, 2); }, {"'beta'"}));
    EXPECT_TRUE(throws_naming([] { (void)G(247, 3.77, -1); }, {"'f_min'", "-1"}));
    EXPECT_TRUE(throws_naming([] { (void)G(247, 3.77, infinity); }, {"'f_min'"}));
}

TEST(TwoRegime, PrintedEq11HasTheConditionalMassesAndMeansFoundIndependently) {
    const auto g = eq11<double>();
    EXPECT_NEAR(g.mass(0.0), 0.888, 5e-4);
    EXPECT_NEAR(g.mass(0.5), 0.991, 5e-4);
    EXPECT_NEAR(g.mass(1.0), 1.006, 5e-4);
    EXPECT_NEAR(g.mean(0.0), 0.66, 5e-3);
    EXPECT_NEAR(g.mean(1.0), 1.45, 5e-3);
    for (double index : {0.0, 0.3, 1.0}) EXPECT_NEAR(g.normalised().mass(index), 1.0, 1e-14);
    // Joint mass and overall mean over I_R ∈ [0, 1] (radii uniform).
    boost::math::quadrature::gauss_kronrod<double, 31> gk;
    const double joint = gk.integrate([&](double i) { return g.mass(i); }, 0.0, 1.0, 5, 1e-13);
    const double first = gk.integrate([&](double i) { return g.mean(i) * g.mass(i); }, 0.0, 1.0, 5, 1e-13);
    EXPECT_NEAR(joint, 0.9768, 5e-5);
    EXPECT_NEAR(first / joint, 1.037, 5e-4);
}

TEST(TwoRegime, SurvivalAndMeanEqualTheIntegralsOfThePdfAt50Digits) {
    const auto g = eq11<reference_real>();
    std::size_t k = 0;
    for (double index : {0.0, 0.25, 0.8, 1.0}) {
        const reference_real i(index);
        const reference_real cut = g.break_point(i);
        auto pdf = [&](const reference_real& f) { return g.pdf(f, i); };
        for (double x : {0.0, 0.4, 1.0, 1.7, 3.0, 12.0}) {
            if (!in_sanitizer_sample(k++)) continue;
            const reference_real numeric = integral_above(pdf, reference_real(x), cut);
            EXPECT_LT(static_cast<double>(abs(g.survival(reference_real(x), i) / numeric - 1)), 1e-28)
                << "x = " << x << ", I = " << index;
        }
        const reference_real mean_numeric =
            integral_above([&](const reference_real& f) { return f * g.pdf(f, i); }, reference_real(0), cut) / g.mass(i);
        EXPECT_LT(static_cast<double>(abs(g.mean(i) / mean_numeric - 1)), 1e-28) << "I = " << index;
    }
}

TEST(TwoRegime, DoubleMatches50DigitsOnBothSidesOfTheBreak) {
    const auto g = eq11<double>();
    const auto ref = at_reference(g);
    for (double index : {0.0, 0.1, 0.5, 0.9, 1.0}) {
        const double f_break = g.break_point(index);
        std::vector<double> xs = log_grid(1e-4, 1e6, 80);
        for (double d : {-1e-9, -1e-13, 0.0, 1e-13, 1e-9}) xs.push_back(f_break * (1 + d));
        for (double x : xs) {
            const reference_real log_s = ref.log_survival(reference_real(x), reference_real(index));
            EXPECT_LT(log_difference(g.log_survival(x, index), log_s), 4e-15) << "x = " << x << ", I = " << index;
            if (log_s > -700) {
                EXPECT_LT(relative_difference(g.survival(x, index), exp(log_s)), 1e-13) << "x = " << x;
            }
        }
    }
}

TEST(TwoRegime, SurvivalIsContinuousAcrossTheBreakAndTheBreakMoves) {
    const auto g = eq11<double>();
    const double index = 0.4;
    const double f_break = g.break_point(index);
    EXPECT_NEAR(f_break * std::cos(-41.6 * M_PI / 180) + index * std::sin(-41.6 * M_PI / 180), 0.9, 1e-15);
    // Across a step of 2e-15 f* the survival may change only by about hazard · 2e-15 f*.
    EXPECT_NEAR(g.survival(f_break * (1 - 1e-15), index) / g.survival(f_break * (1 + 1e-15), index), 1.0, 1e-13);
}

TEST(TwoRegime, RejectsBadParametersAndIndicesNamingThem) {
    using G = crushprob::two_regime_force<double>;
    EXPECT_TRUE(throws_naming([] { (void)G(-0.74, 0.4, 0.34, 20.3, -4.67, -41.6, 0.9); }, {"'A1'"}));
    EXPECT_TRUE(throws_naming([] { (void)G(0.74, not_a_number, 0.34, 20.3, -4.67, -41.6, 0.9); }, {"'mu'"}));
    EXPECT_TRUE(throws_naming([] { (void)G(0.74, 0.4, 0, 20.3, -4.67, -41.6, 0.9); }, {"'sigma'"}));
    EXPECT_TRUE(throws_naming([] { (void)G(0.74, 0.4, 0.34, -1, -4.67, -41.6, 0.9); }, {"'A2'"}));
    EXPECT_TRUE(throws_naming([] { (void)G(0.74, 0.4, 0.34, 20.3, 4.67, -41.6, 0.9); }, {"'B2'", "4.67"}));
    EXPECT_TRUE(throws_naming([] { (void)G(0.74, 0.4, 0.34, 20.3, -4.67, 95, 0.9); }, {"'theta_deg'", "95"}));
    EXPECT_TRUE(throws_naming([] { (void)G(0.74, 0.4, 0.34, 20.3, -4.67, -41.6, infinity); }, {"'u_break'"}));
    EXPECT_TRUE(throws_naming([] { (void)G(0, 0.4, 0.34, 0, -4.67, -41.6, 0.9); }, {"zero mass"}));
    const auto g = eq11<double>();
    EXPECT_TRUE(throws_naming([&] { g.survival(1.0, 1.5); }, {"'radius_index'", "1.5"}));
    EXPECT_TRUE(throws_naming([&] { g.pdf(1.0, not_a_number); }, {"'radius_index'"}));
}
