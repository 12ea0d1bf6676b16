// Eq. 7 in closed form: Eq. 1 with an integer power b and a power-law strength
// k Φ^{ν−1}, ν > 0, is P = (k/ν) F̄^ν e^{−d} c^{−ν−1} [T(y_lo) − T(y_hi)]
// (docs/theory.md, section 2.1). Judged against the generic quadrature of the
// same models at 50 digits (crush_probability_generic, an independent algorithm),
// over the paper's scene and random scenes far from it, in double and at 50 digits;
// and where it must decline (b not an integer, ends too close) the generic path
// must answer instead.

#include <crushprob/force/power_exponential.hpp>
#include <crushprob/force/power_exponential_moments.hpp>
#include <crushprob/paper.hpp>
#include <crushprob/probability.hpp>
#include <crushprob/strength/power_law.hpp>

#include <crushprob_test_support.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <vector>

using crushprob_test::options;
using crushprob_test::reference_real;
using crushprob_test::true_error;

namespace {

struct eq7_parameters {
    double a, b, c, d, k, exponent, min, max;
};

template <class Real>
auto scene_of(const eq7_parameters& p) {
    return crushprob::make_scene(crushprob::power_exponential_force<Real>(Real(p.a), Real(p.b), Real(p.c), Real(p.d)),
                                 crushprob::power_law_strength<Real>(Real(p.k), Real(p.exponent), Real(p.min), Real(p.max)));
}

reference_real generic_log_probability(const eq7_parameters& p, double fbar) {
    return crushprob::detail::crush_probability_generic(scene_of<reference_real>(p), reference_real(fbar),
                                                        reference_real("1e-30"))
        .log_value;
}

/// Whether the closed form answered: it reports the ends it evaluated, 1 or 2.
bool closed(const crushprob::probability_result<double>& r) { return r.evaluations <= 2; }

const eq7_parameters paper{2.6, 53, 15, 54, 0.0395, -0.5, 160, 640};

}  // namespace

TEST(Eq7ClosedForm, AgreesWithTheGenericQuadratureAtFiftyDigits) {
    // The derivation itself: at 50 digits the two algorithms agree to the generic
    // quadrature's 1e-30 (1e-28 asked), for the root order and others, a = 0 and
    // b = 0, a zero lower strength. The paper's scene is answered at every F̄; the
    // others decline where their strength range sits low in g (at 150 and 1000 N).
    const std::vector<eq7_parameters> scenes{
        paper,
        {0.0, 0.0, 2.0, 0.0, 1.0, -0.5, 0.0, 10.0},
        {1.0, 5.0, 3.0, 1.0, 0.2, 0.0, 1.0, 50.0},
        {2.6, 63.0, 15.0, 54.0, 1e-4, 1.5, 10.0, 1000.0},
        {0.3, 1.0, 0.5, 0.0, 2.0, -0.9, 5.0, 60.0},
    };
    int answered = 0;
    for (const auto& p : scenes) {
        const auto sc = scene_of<reference_real>(p);
        for (double f : {0.5, 3.0, 20.0, 150.0, 1000.0}) {
            const auto fast = crush_probability(sc, reference_real(f), options(reference_real("1e-30")));
            if (p.b == paper.b || f <= 20) {
                ASSERT_LE(fast.evaluations, 2u) << "b = " << p.b << ", F = " << f;
            }
            if (fast.evaluations > 2) continue;
            ++answered;
            const reference_real slow = generic_log_probability(p, f);
            EXPECT_LT(static_cast<double>(abs(fast.log_value - slow)), 1e-28 * (1 + std::abs(static_cast<double>(slow))))
                << "b = " << p.b << ", exponent = " << p.exponent << ", F = " << f;
        }
    }
    EXPECT_GE(answered, 18);  // of the 25 pairs: the paper's 5, and 13 of the other 20
}

TEST(Eq7ClosedForm, PaperSceneInDoubleIsWithinAFewUlps) {
    // From 1 N (P = 1e-1400) to 1000 N: the closed form answers, and its value is
    // within 2e-15 of the truth where P is a normal double (the generic quadrature
    // it replaced reached 1.4e-14 over 10 … 300 N), ln P within ε|ln P| below.
    const auto sc = scene_of<double>(paper);
    for (int i = 0; i <= 60; ++i) {
        const double f = std::pow(10.0, 3.0 * i / 60);
        const auto r = crush_probability(sc, f);
        ASSERT_TRUE(closed(r)) << f;
        const reference_real ref = generic_log_probability(paper, f);
        const double truth = true_error(r, ref);
        EXPECT_LE(truth, r.rel_error) << f;
        if (r.log_value > std::log(1e-300)) {
            const double value_error = crushprob_test::relative_difference(r.value, exp(ref));
            EXPECT_LT(value_error, 2e-15) << f;
        } else {
            EXPECT_LT(truth, 4 * 2.3e-16 * std::abs(r.log_value)) << f;
        }
    }
}

TEST(Eq7ClosedForm, RandomScenesFarFromThePaperAreHonestAndAccurate) {
    // a in [0, 10], integer b in [0, 63], c in [0.1, 100], strength exponents in
    // (−1, 1.5], Φ_lo zero or in [1, 1000], Φ_hi/Φ_lo up to 100; F̄ where the
    // weakest grain sits at cΦ_lo/F̄ between 0.01 and 2000 (P from near one to
    // e^{−2000}). Every estimate bounds the true error; where the closed form
    // answers the error is a few ε(1 + |ln P|).
    std::mt19937_64 engine(20261216);
    auto uniform = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(engine); };
    auto log_uniform = [&](double lo, double hi) { return std::exp(uniform(std::log(lo), std::log(hi))); };
    int answered = 0, cases = 0;
    for (int n = 0; n < 120; ++n) {
        eq7_parameters p{};
        p.a = uniform(0, 10);
        p.b = std::floor(uniform(0, 64));
        p.c = log_uniform(0.1, 100);
        p.exponent = n % 4 == 0 ? -0.5 : uniform(-0.999, 1.5);
        p.min = n % 5 == 0 ? 0.0 : log_uniform(1, 1000);
        p.max = (p.min > 0 ? p.min : log_uniform(1, 1000)) * log_uniform(1.01, 100);
        p.k = log_uniform(1e-3, 1e3);
        // d normalises g at 50 digits, so both types solve the same problem.
        p.d = static_cast<double>(
            crushprob::power_exponential_force<reference_real>(p.a, p.b, p.c, 0).log_survival(reference_real(0)));
        const double weakest = p.min > 0 ? p.min : p.max;
        const double f = p.c * weakest / log_uniform(0.01, 2000);
        const auto r = crush_probability(scene_of<double>(p), f, options(1e-12));
        const reference_real ref = generic_log_probability(p, f);
        const double truth = true_error(r, ref);
        ++cases;
        EXPECT_LE(truth, r.rel_error) << "case " << n << ": b = " << p.b << ", exponent = " << p.exponent << ", F = " << f;
        if (!closed(r) && std::getenv("CRUSHPROB_VERBOSE"))
            std::printf("declined: a %g b %g c %g exponent %g min %g max %g F %g y_lo %g ln P %g\n", p.a, p.b, p.c,
                        p.exponent, p.min, p.max, f, p.c * p.min / f, r.log_value);
        if (closed(r)) {
            ++answered;
            EXPECT_LT(truth, 8 * 2.3e-16 * (1 + std::abs(r.log_value)))
                << "case " << n << ": b = " << p.b << ", exponent = " << p.exponent << ", F = " << f;
        }
    }
    std::printf("[closed form] answered %d of %d random scenes\n", answered, cases);
    // It declines where the strength range sits low in g, below its mode (most of
    // g lies beyond Φ_hi/F̄: T(y_hi) > T(y_lo)/2), 50 of these 120 scenes, whose
    // F̄ are drawn to put the weakest grain anywhere in g; fewer answers would mean
    // it lost ground. (CRUSHPROB_VERBOSE=1 lists the declines.)
    EXPECT_GE(answered, 70);
}

TEST(Eq7ClosedForm, DeclinesWhereItDoesNotServeAndTheGenericPathAnswers) {
    // b = 52.5 is not an integer; Φ_hi/Φ_lo = 1.001 puts the ends so close that the
    // difference T(y_lo) − T(y_hi) would cancel; at 1e4 N Eq. 3's range sits where
    // almost all of g lies beyond it (T(y_hi) > T(y_lo)/2).
    eq7_parameters half = paper;
    half.b = 52.5;
    eq7_parameters narrow = paper;
    narrow.max = 160.16;
    const std::vector<std::pair<eq7_parameters, double>> cases{{half, 80.0}, {narrow, 80.0}, {paper, 1e4}};
    for (const auto& [p, f] : cases) {
        const auto r = crush_probability(scene_of<double>(p), f, options(1e-12));
        EXPECT_GT(r.evaluations, 2u) << "b = " << p.b << ", max = " << p.max << ", F = " << f;
        const reference_real ref = generic_log_probability(p, f);
        EXPECT_LE(true_error(r, ref), r.rel_error) << "b = " << p.b << ", max = " << p.max << ", F = " << f;
        EXPECT_LE(true_error(r, ref), 1e-12) << "b = " << p.b << ", max = " << p.max << ", F = " << f;
    }
}

TEST(Eq7ClosedForm, SteepStrengthFarBelowOneNewtonAgreesInBothPaths) {
    // Found by a random sweep of the closed form against the generic path: a
    // strength k Φ^62.2 on [7.7e-6, 8.1e-4] N with Eq. 1 at b = 54 and 54.5. The
    // generic path was off by ln √2 at every F̄ (the power law's mass, see
    // test_strength_models) and, at 3e-9 N, by 0.46 more with an estimate of 2e-4:
    // H(xF̄) there is below the normal doubles while H/mass is not, and the
    // by-parts integrand now forms H/mass from ratios.
    for (double b : {54.0, 54.5}) {
        const eq7_parameters p{5.53384, b, 0.0324176, 1514.86, 4.09793e-06, 62.2203, 7.73426e-06, 0.000806051};
        for (double f : {3.04519e-09, 1e-8, 1e-6}) {
            const auto r = crush_probability(scene_of<double>(p), f, options(1e-12));
            const reference_real ref = generic_log_probability(p, f);
            EXPECT_LE(true_error(r, ref), r.rel_error) << "b = " << b << ", F = " << f;
            EXPECT_LT(true_error(r, ref), 1e-11) << "b = " << b << ", F = " << f;
            const auto generic = crushprob::detail::crush_probability_generic(scene_of<double>(p), f, 1e-12);
            EXPECT_LE(true_error(generic, ref), generic.rel_error) << "b = " << b << ", F = " << f;
            EXPECT_LT(true_error(generic, ref), 1e-11) << "b = " << b << ", F = " << f;
        }
    }
}

TEST(Eq7ClosedForm, SteepStrengthOverAWideRangeFindsThePeakInLogSpace) {
    // k Φ^62.2 on [1e-6, 1] N (rejected as "mass -nan" before K7) with Eq. 1 at
    // b = 54.5, generic path: at 1e-6 N, H/mass is below e^{−870} wherever g lives
    // and only the log-space pass can sum it; its scan for the scale stepped by a
    // 64th of x_hi − x_lo = 1e6 where g rises from x_lo = 1, passed over the peak of
    // g·H at x ≈ 8, and returned ln P = −∞ with an estimate of 1.4e-14 (K9).
    for (double b : {54.0, 54.5}) {
        const eq7_parameters p{2.6, b, 15, 54, 1, 62.2, 1e-6, 1};
        for (double f : {1e-8, 1e-6, 1e-3}) {
            const auto r = crush_probability(scene_of<double>(p), f, options(1e-12));
            const reference_real ref = generic_log_probability(p, f);
            EXPECT_LE(true_error(r, ref), r.rel_error) << "b = " << b << ", F = " << f;
            EXPECT_LT(true_error(r, ref), 1e-11) << "b = " << b << ", F = " << f;
        }
    }
}

TEST(Eq7ClosedForm, ExcessMomentPolynomialServesOnlyIntegerPowersInRange) {
    EXPECT_TRUE(crushprob::detail::excess_moment_polynomial<double>(2.6, 53, 15, 54, 0.5).serves());
    EXPECT_TRUE(crushprob::detail::excess_moment_polynomial<double>(0, 0, 1, 0, 0.5).serves());
    EXPECT_FALSE(crushprob::detail::excess_moment_polynomial<double>(2.6, 52.5, 15, 54, 0.5).serves());
    EXPECT_FALSE(crushprob::detail::excess_moment_polynomial<double>(2.6, 64, 15, 54, 0.5).serves());
    EXPECT_FALSE(crushprob::detail::excess_moment_polynomial<double>(2.6, 53, 15, 54, 0.0).serves());
    // ln D by the polynomial in 1/y is ln of D itself, where both are in range.
    const crushprob::detail::excess_moment_polynomial<double> eq1(2.6, 53, 15, 54, 0.5);
    for (double y : {1.0, 3.0, 40.0, 700.0, 1e5})
        EXPECT_NEAR(eq1.log_polynomial(y), std::log(eq1.polynomial(y)), 1e-13 * std::abs(std::log(eq1.polynomial(y)))) << y;
    // e^{−d} below long double's range: the scale is not a number it can hold.
    EXPECT_FALSE(crushprob::detail::excess_moment_polynomial<double>(2.6, 53, 15, 1e5, 0.5).serves());
}
