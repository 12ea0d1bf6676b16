// P(F̄) for the paper's scenes: against the independent 40-digit spot values of
// shared/paper/NOTES.md, and double against the 50-digit instantiation of the
// same scenes over a dense grid of F̄ from 1 to 1000 N.

#include <crushprob/force/callable.hpp>
#include <crushprob/force/exponential_tail.hpp>
#include <crushprob/force/power_exponential.hpp>
#include <crushprob/force/two_regime.hpp>
#include <crushprob/paper.hpp>
#include <crushprob/probability.hpp>
#include <crushprob/size/uniform_radius.hpp>
#include <crushprob/strength/characteristic_stress.hpp>
#include <crushprob/strength/power_law.hpp>
#include <crushprob/strength/weibull_characteristic_stress.hpp>

#include <crushprob_test_support.hpp>

#include <boost/math/constants/constants.hpp>
#include <boost/math/special_functions/erf.hpp>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

using crushprob_test::log_difference;
using crushprob_test::reference_real;
using crushprob_test::relative_difference;
using crushprob_test::throws_naming;

namespace {

// The paper's models with the double constants in every precision: the
// 50-digit references then solve the problem the double code solves.
using crushprob::paper::as_double;
template <class Real>
auto eq3() { return crushprob::paper::eq3_strength<Real, as_double>(); }
template <class Real>
auto eq7_scene() { return crushprob::paper::eq7_scene<Real, as_double>(); }
template <class Real>
auto eq8_scene() { return crushprob::paper::eq8_scene<Real, as_double>(); }
template <class Real>
auto eq11() { return crushprob::paper::eq11_force<Real, as_double>(); }
template <class Real>
auto eq15_scene() { return crushprob::paper::eq15_scene<Real, as_double>(); }

template <class Real>
crushprob::evaluation_options<Real> reference_options() {
    crushprob::evaluation_options<Real> o;
    o.relative_tolerance = Real("1e-30");
    return o;
}

std::vector<double> dense_grid() {
    std::vector<double> out;
    for (int k = 0; k <= 60; ++k) out.push_back(std::pow(10.0, 3.0 * k / 60));  // 1 … 1000 N
    return out;
}

// |P − P_ref|/P_ref where P_ref is a normal double, else the relative error of ln P.
double error_against(const crushprob::probability_result<double>& r, const crushprob::probability_result<reference_real>& ref) {
    if (ref.log_value > std::log(1e-300)) return relative_difference(r.value, ref.value);
    return log_difference(r.log_value, ref.log_value);
}

/// Eq. 8's closed form in 50 digits, (kα/β) √(πF̄/β) [erfc(√t_lo) − erfc(√t_hi)],
/// from the double parameters the scene holds.
reference_real eq8_in_fifty_digits(double k, double alpha, double beta, double lo, double hi, double fbar) {
    const reference_real t_lo = reference_real(beta) * lo / fbar, t_hi = reference_real(beta) * hi / fbar;
    return reference_real(k) * alpha * boost::math::constants::root_pi<reference_real>() *
           sqrt(reference_real(fbar) / beta) / beta * (boost::math::erfc(sqrt(t_lo)) - boost::math::erfc(sqrt(t_hi)));
}

}  // namespace

TEST(SpotValues, Eq7Eq8Eq15MatchTheIndependent40DigitEvaluation) {
    struct row { double fbar, eq7, eq8, eq15; };
    // shared/paper/NOTES.md, "Spot values": printed constants, no renormalisation.
    const row rows[] = {
        {20, 3.63910066548933e-25, 8.51797679671026e-14, 7.95149059787639e-14},
        {40, 1.99805781728314e-9, 5.9440861665464e-7, 1.92693147653068e-7},
        {80, 5.96643247211233e-4, 2.17744462145783e-3, 4.50486657622566e-4},
        {150, 2.78073721836054e-2, 1.32192123180153e-1, 2.53075294702554e-2},
    };
    for (const auto& r : rows) {
        EXPECT_NEAR(crush_probability(eq7_scene<double>(), r.fbar).value / r.eq7, 1.0, 1e-12) << r.fbar;
        EXPECT_NEAR(crush_probability(eq8_scene<double>(), r.fbar).value / r.eq8, 1.0, 1e-12) << r.fbar;
        EXPECT_NEAR(crush_probability(eq15_scene<double>(), r.fbar).value / r.eq15, 1.0, 1e-12) << r.fbar;
    }
}

TEST(DenseGrid, Eq7InDoubleMatches50DigitsFrom1To1000N) {
    const auto sc = eq7_scene<double>();
    const auto ref = eq7_scene<reference_real>();
    for (double f : dense_grid()) {
        const auto r = crush_probability(sc, f);
        const auto rr = crush_probability(ref, reference_real(f), reference_options<reference_real>());
        EXPECT_LT(error_against(r, rr), 1e-12) << "F = " << f;
        EXPECT_TRUE(r.valid) << f;
    }
}

TEST(DenseGrid, Eq8InDoubleMatches50DigitsAndIsFlaggedOutsideItsDomain) {
    const auto sc = eq8_scene<double>();
    const auto ref = eq8_scene<reference_real>();
    for (double f : dense_grid()) {
        const auto r = crush_probability(sc, f);
        const auto rr = crush_probability(ref, reference_real(f), reference_options<reference_real>());
        EXPECT_LT(error_against(r, rr), 1e-12) << "F = " << f;
        // Eq. 2 holds for f ≥ 2; Eq. 3's Φ ≥ 160 N keeps every Φ/F̄ there only up to 80 N.
        EXPECT_EQ(r.within_domain, f <= 80) << f;
        EXPECT_EQ(r.valid, f <= 80) << f;
    }
}

TEST(DenseGrid, Eq15InDoubleMatches50DigitsFrom1To1000N) {
    const auto sc = eq15_scene<double>();
    const auto ref = eq15_scene<reference_real>();
    for (double f : dense_grid()) {
        const auto r = crush_probability(sc, f);
        const auto rr = crush_probability(ref, reference_real(f), reference_options<reference_real>());
        EXPECT_LT(error_against(r, rr), 1e-12) << "F = " << f;
        EXPECT_TRUE(r.valid) << f;
    }
}

TEST(DeepTail, LogProbabilityStaysExactWhereTheValueUnderflows) {
    for (double f : {1e-3, 1e-2, 0.1, 0.5}) {
        const auto r7 = crush_probability(eq7_scene<double>(), f);
        const auto r8 = crush_probability(eq8_scene<double>(), f);
        const auto r15 = crush_probability(eq15_scene<double>(), f);
        EXPECT_LT(log_difference(r7.log_value, crush_probability(eq7_scene<reference_real>(), reference_real(f),
                                                                 reference_options<reference_real>()).log_value), 1e-12) << f;
        EXPECT_LT(log_difference(r8.log_value, crush_probability(eq8_scene<reference_real>(), reference_real(f),
                                                                 reference_options<reference_real>()).log_value), 1e-12) << f;
        EXPECT_LT(log_difference(r15.log_value, crush_probability(eq15_scene<reference_real>(), reference_real(f),
                                                                  reference_options<reference_real>()).log_value), 1e-12) << f;
        EXPECT_TRUE(std::isfinite(r7.log_value) && std::isfinite(r8.log_value) && std::isfinite(r15.log_value));
    }
}

TEST(Eq8, ProbabilityAboveOneOutsideTheDomainIsFlaggedNotHidden) {
    const auto r = crush_probability(eq8_scene<double>(), 300.0);
    EXPECT_NEAR(r.value, 1.836, 5e-4);  // NOTES.md: Eq. 8 leaves its domain and gives 1.836 at 300 N
    EXPECT_FALSE(r.valid);
    EXPECT_FALSE(r.within_domain);
}

TEST(Eq8, ClosedFormAgreesWithTheGenericQuadratureOfTheSameModels) {
    // The same exponential tail as a plain callable takes the generic path:
    // a survival by exp–sinh inside the strength quadrature.
    auto tail = crushprob::make_callable_force<double>([](double f) { return 247 * std::exp(-3.77 * f); });
    const auto generic = crushprob::make_scene(tail, eq3<double>());
    for (double f : {10.0, 30.0, 80.0}) {
        crushprob::evaluation_options<double> o;
        o.relative_tolerance = 1e-9;
        const auto closed = crush_probability(eq8_scene<double>(), f);
        const auto numeric = crush_probability(generic, f, o);
        EXPECT_NEAR(numeric.value / closed.value, 1.0, 1e-9) << f;
        EXPECT_GT(numeric.evaluations, closed.evaluations);
    }
}

// t = βΦ/F̄ reaches hundreds in Eq. 8's direct form, where erfc(√t) turns a
// relative error η of the root into 2tη of its value: the root, taken from t in
// double, is off by up to ε, so without the Taylor term that takes its
// rounding back P would be off by up to 2εt (1300ε at t = 650; 680ε seen). Against the
// closed form in 50 digits, over random scenes with t_lo from 2 to 650 and
// Φ_hi ≥ 2Φ_lo, so that erfc(√t_hi) ≤ erfc(√t_lo)/2 and P, a normal double, is
// the plain difference times constants (not e^{ln P}, which carries ε|ln P|).
TEST(Eq8, ClosedFormIsWithinTenUlpsWhereTIsHundreds) {
    std::mt19937_64 rng(8);
    std::uniform_real_distribution<double> unit(0, 1);
    int checked = 0;
    double worst = 0, worst_t = 0;
    while (checked < 3000) {
        const double beta = 0.5 * std::pow(80.0, unit(rng)), lo = 10 * std::pow(100.0, unit(rng));
        const double hi = lo * (2 + 9 * unit(rng)), fbar = std::pow(1000.0, unit(rng));
        const double t = beta * lo / fbar;
        if (!(t >= 2 && t <= 650)) continue;
        const auto sc = crushprob::make_scene(crushprob::exponential_tail_force<double>(247, beta, 0),
                                              crushprob::power_law_strength<double>(0.0395, -0.5, lo, hi));
        const auto r = crush_probability(sc, fbar);
        if (!(r.value > 1e-280)) continue;
        ++checked;
        const double error = relative_difference(r.value, eq8_in_fifty_digits(0.0395, 247, beta, lo, hi, fbar));
        if (error > worst) {
            worst = error;
            worst_t = t;
        }
    }
    EXPECT_LE(worst, 10 * std::numeric_limits<double>::epsilon()) << "at t = " << worst_t;
}

// βΦ and F̄ both deep in the subnormals (β = 1e-170, Φ from 1e-150, F̄ from
// 1e-321): t = βΦ/F̄ is of order ten, but βΦ in double keeps about 11 bits,
// and a root taken from it would be off by up to 1e-4 relative, beyond what
// the first-order term mends (2(ra)², 1e-6 of P and more). The root then comes
// from the working precision.
TEST(Eq8, SubnormalProductAndMeanForceTakeTheRootOfTheWorkingT) {
    const double beta = 1e-170, lo = 1e-150, hi = 4e-150, alpha = 1e-85, k = 1e-10;
    const auto sc = crushprob::make_scene(crushprob::exponential_tail_force<double>(alpha, beta, 0),
                                          crushprob::power_law_strength<double>(k, -0.5, lo, hi));
    for (double fbar : {1e-321, 1.5e-321, 2e-321, 3e-321, 5e-321}) {
        const auto r = crush_probability(sc, fbar);
        ASSERT_TRUE(std::isfinite(r.log_value)) << fbar;
        const double error = crushprob_test::true_error(r, log(eq8_in_fifty_digits(k, alpha, beta, lo, hi, fbar)));
        EXPECT_LE(error, 16 * std::numeric_limits<double>::epsilon() * (1 + std::abs(r.log_value)))
            << "F = " << fbar << ", t_lo = " << static_cast<double>(reference_real(beta) * lo / fbar)
            << ", ln P = " << r.log_value;
    }
}

TEST(Tolerance, TheErrorEstimateBoundsTheTrueErrorAndLooserToleranceCostsLess) {
    const auto ref = crush_probability(eq15_scene<reference_real>(), reference_real(60), reference_options<reference_real>());
    std::size_t previous_cost = std::numeric_limits<std::size_t>::max();
    for (double tol : {1e-12, 1e-9, 1e-6, 1e-4}) {
        crushprob::evaluation_options<double> o;
        o.relative_tolerance = tol;
        const auto r = crush_probability(eq15_scene<double>(), 60.0, o);
        const double truth = relative_difference(r.value, ref.value);
        EXPECT_LE(truth, tol) << tol;
        EXPECT_LE(truth, r.rel_error + 1e-15) << tol;
        EXPECT_LE(r.evaluations, previous_cost) << tol;
        previous_cost = r.evaluations;
    }
}

TEST(Eq13, WeibullStrengthPerSizeWithEq11MatchesFiftyDigits) {
    auto make = [](auto zero) {
        using Real = decltype(zero);
        return crushprob::make_scene(eq11<Real>(),
                                     crushprob::weibull_characteristic_stress_strength<Real>(Real(3), Real(40e6), Real(1.5e-3)),
                                     crushprob::uniform_radius<Real>(Real(1e-3), Real(2e-3)));
    };
    // The nested 50-digit quadrature is costly: a 1e-14 reference suffices to judge 1e-11.
    crushprob::evaluation_options<reference_real> o;
    o.relative_tolerance = reference_real("1e-14");
    for (double f : {60.0}) {
        const auto r = crush_probability(make(0.0), f);
        const auto rr = crush_probability(make(reference_real(0)), reference_real(f), o);
        EXPECT_LT(error_against(r, rr), 1e-11) << f;
    }
}

TEST(Inverse, MeanForceAtProbabilityAndOnsetInvertP) {
    const auto sc = eq15_scene<double>();
    for (double target : {1e-10, 1e-4, 0.01}) {
        const double f = crushprob::mean_force_at_probability(sc, target);
        EXPECT_NEAR(crush_probability(sc, f).value / target, 1.0, 1e-10) << target;
    }
    const double onset = crushprob::onset_mean_force(eq7_scene<double>(), 8943.0);
    EXPECT_NEAR(crush_probability(eq7_scene<double>(), onset).value * 8943.0, 1.0, 1e-10);
    EXPECT_TRUE(throws_naming([&] { crushprob::mean_force_at_probability(sc, 1.5); }, {"'target'", "1.5"}));
    EXPECT_TRUE(throws_naming([&] { crushprob::onset_mean_force(sc, 0.5); }, {"'grains'", "0.5"}));
    // The printed Eq. 1 has mass 0.3998: P never reaches 0.5.
    EXPECT_THROW(crushprob::mean_force_at_probability(eq7_scene<double>(), 0.5), crushprob::computation_error);
}

TEST(Curve, MatchesPointEvaluations) {
    Eigen::ArrayXd grid = Eigen::ArrayXd::LinSpaced(7, 10, 300);
    const auto curve = crushprob::crush_probability_curve(eq7_scene<double>(), grid);
    for (Eigen::Index k = 0; k < grid.size(); ++k)
        EXPECT_EQ(curve.value[k], crush_probability(eq7_scene<double>(), grid[k]).value);
}

TEST(BadInput, MeanForceAndToleranceAreRejectedNamingThem) {
    const auto sc = eq7_scene<double>();
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double inf = std::numeric_limits<double>::infinity();
    for (double f : {0.0, -1.0, nan, inf})
        EXPECT_TRUE(throws_naming([&] { crush_probability(sc, f); }, {"'mean_force'"})) << f;
    for (double tol : {0.0, 1e-20, nan, 2.0}) {
        crushprob::evaluation_options<double> o;
        o.relative_tolerance = tol;
        EXPECT_TRUE(throws_naming([&] { crush_probability(sc, 50.0, o); }, {"'relative_tolerance'"})) << tol;
        EXPECT_TRUE(throws_naming([&] { crush_probability(eq8_scene<double>(), 50.0, o); }, {"'relative_tolerance'"})) << tol;
    }
}
