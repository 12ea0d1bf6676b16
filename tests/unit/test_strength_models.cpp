// Strength models: double against cpp_bin_float_50, cdf against the integral
// of the pdf, quantile round trips, the paper's Eqs. 3, 9 and 14, bad input.

#include <crushprob/size/uniform_radius.hpp>
#include <crushprob/strength/callable.hpp>
#include <crushprob/strength/characteristic_stress.hpp>
#include <crushprob/strength/dependence.hpp>
#include <crushprob/strength/lognormal.hpp>
#include <crushprob/strength/power_law.hpp>
#include <crushprob/strength/uniform.hpp>
#include <crushprob/strength/weibull.hpp>
#include <crushprob/strength/weibull_characteristic_stress.hpp>

#include <boost/math/quadrature/gauss_kronrod.hpp>
#include <boost/math/special_functions/expm1.hpp>
#include <boost/multiprecision/cpp_bin_float.hpp>

#include <crushprob_test_support.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace {

using mp = crushprob_test::reference_real;
using mp_function = std::function<mp(const mp&)>;
using crushprob::strength_dependence;

const double nan = std::numeric_limits<double>::quiet_NaN();
const double inf = std::numeric_limits<double>::infinity();

/// |x - ref| / |ref|. Below the smallest normal double no relative accuracy
/// is possible, so there x must be within that smallest normal of ref.
double relative_error(double x, const mp& ref) {
    if (boost::math::isinf(ref)) return x == static_cast<double>(ref) ? 0.0 : inf;
    const mp tiny(std::numeric_limits<double>::min());
    if (abs(ref) < tiny) return abs(mp(x) - ref) <= tiny ? 0.0 : inf;
    return static_cast<double>(abs((mp(x) - ref) / ref));
}

/// ∫_a^b f at 50 digits; one instantiation of the integrator for every test.
mp integrate(const mp_function& f, const mp& a, const mp& b) {
    return boost::math::quadrature::gauss_kronrod<mp, 31>::integrate(f, a, b, 20, mp(1e-35));
}

/// The expression throws invalid_parameter naming the parameter (a string literal).
#define EXPECT_INVALID(expression, parameter)                                        \
    EXPECT_TRUE(crushprob_test::throws_naming<crushprob::invalid_parameter>(        \
        [&] { (void)(expression); }, {"'" parameter "'"}))

/// pdf, cdf and survival on phis, quantile on ps, double against 50 digits.
template <class Double, class Multi>
void expect_agreement(const Double& d, const Multi& m, const std::vector<double>& phis,
                      const std::vector<double>& ps, double tolerance = 1e-13) {
    for (double phi : phis) {
        EXPECT_LE(relative_error(d.pdf(phi), m.pdf(mp(phi))), tolerance) << "pdf at " << phi;
        EXPECT_LE(relative_error(d.cdf(phi), m.cdf(mp(phi))), tolerance) << "cdf at " << phi;
        EXPECT_LE(relative_error(d.survival(phi), m.survival(mp(phi))), tolerance)
            << "survival at " << phi;
    }
    for (double p : ps)
        EXPECT_LE(relative_error(d.quantile(p), m.quantile(mp(p))), tolerance) << "quantile at " << p;
}

/// quantile inverts the normalised cdf, and the cdf the quantile, up to the
/// conditioning of the inversion: a rounding of Φ by ε·Φ moves the cdf by
/// ε·Φ·pdf, and a rounding of p by ε·p moves Φ by ε·p/pdf.
template <class Model>
void expect_round_trip(const Model& model, const std::vector<double>& phis,
                       const std::vector<double>& ps, double tolerance = 1e-13) {
    const double eps = std::numeric_limits<double>::epsilon();
    for (double phi : phis) {
        const double p = model.cdf(phi) / model.mass();
        const double density = model.pdf(phi) / model.mass();
        EXPECT_NEAR(model.quantile(p), phi, tolerance * phi + 4 * eps * p / density)
            << "quantile(cdf) at " << phi;
    }
    for (double p : ps) {
        const double phi = model.quantile(p);
        const double density = model.pdf(phi) / model.mass();
        EXPECT_NEAR(model.cdf(phi) / model.mass(), p, tolerance * p + 4 * eps * phi * density)
            << "cdf(quantile) at " << p;
    }
}

/// cdf(b) - cdf(a) and survival(a) - survival(b) against ∫_a^b pdf, at 50 digits.
template <class Multi>
void expect_cdf_is_integral(const Multi& m, const std::vector<double>& points) {
    for (std::size_t i = 0; i + 1 < points.size(); ++i) {
        const mp a(points[i]);
        const mp b(points[i + 1]);
        const mp area = integrate([&m](const mp& x) { return m.pdf(x); }, a, b);
        EXPECT_LE(relative_error(static_cast<double>(m.cdf(b) - m.cdf(a)), area), 1e-15);
        EXPECT_LT(static_cast<double>(abs((m.cdf(b) - m.cdf(a) - area) / area)), 1e-28)
            << "cdf on [" << points[i] << ", " << points[i + 1] << "]";
        EXPECT_LT(static_cast<double>(abs((m.survival(a) - m.survival(b) - area) / area)), 1e-28)
            << "survival on [" << points[i] << ", " << points[i + 1] << "]";
    }
}

const std::vector<double> probabilities{0,    1e-300, 1e-15, 1e-8, 0.001, 0.1,         0.25,
                                        0.5,  0.75,   0.9,   0.99, 0.999, 1 - 1e-9,   1 - 1e-15,
                                        1};

// ---------------------------------------------------------------- power law

template <class R>
crushprob::power_law_strength<R> eq3() {
    return crushprob::power_law_strength<R>(R(0.0395), R(-0.5), R(160), R(640));
}

TEST(PowerLawStrength, Eq3MassIsAsPrinted) {
    // NOTES.md: Eq. 3 integrates to 0.99928 over [160, 640] N.
    EXPECT_NEAR(eq3<double>().mass(), 0.99928, 0.5e-5);
    // And the closed form 2k(√640 - √160) it must equal.
    EXPECT_NEAR(eq3<double>().mass(), 0.0395 * 2 * (std::sqrt(640.0) - std::sqrt(160.0)), 1e-15);
    EXPECT_NEAR(eq3<double>().normalised().mass(), 1.0, 1e-15);
    EXPECT_EQ(crushprob::power_law_strength<double>::dependence, strength_dependence::none);
}

TEST(PowerLawStrength, DoubleAgreesWithFiftyDigits) {
    const std::vector<double> phis{100,   160,   160.000001, 170,    250,         360,
                                   500,   639.9, 640 - 1e-9, 640 - 1e-12, 640, 700};
    expect_agreement(eq3<double>(), eq3<mp>(), phis, probabilities);
    // Exponents around the logarithmic special case a = -1, and a positive one from 0.
    for (double a : {-1.0, -1.0 + 1e-9, -1.0 - 1e-7, -2.5, 0.0, 1.7}) {
        // From 0 only where the density is bounded there; near a = -1 it piles
        // all of its mass against 0 and the quantiles underflow.
        const double lo = a >= 0 ? 0.0 : 1.0;
        const crushprob::power_law_strength<double> d(2.0, a, lo, 10.0);
        const crushprob::power_law_strength<mp> m(mp(2.0), mp(a), mp(lo), mp(10.0));
        expect_agreement(d, m, {0.5, 1, 1.0 + 1e-10, 3, 9.99, 10 - 1e-11}, probabilities);
    }
}

TEST(PowerLawStrength, SteepPowerWhoseLowerEndUnderflowsKeepsItsMass) {
    // a = 62.2 on [7.7e-6, 8.1e-4] N: Φ_lo^{a+1} = e^{−744.7} is below the
    // subnormal doubles' resolution, the mass k ∫ Φ^a is e^{−462}. Factored from
    // the lower end the mass came out √2 too large (found by a random scene sweep).
    const double k = 4.09793e-06, a = 62.2203, lo = 7.73426e-06, hi = 0.000806051;
    const crushprob::power_law_strength<double> d(k, a, lo, hi);
    const crushprob::power_law_strength<mp> m{mp(k), mp(a), mp(lo), mp(hi)};
    EXPECT_LT(crushprob_test::relative_difference(d.mass(), m.mass()), 1e-13);
    for (double phi : {1e-4, 5e-4, 8e-4})
        EXPECT_LT(crushprob_test::relative_difference(d.cdf(phi), m.cdf(mp(phi))), 1e-13) << phi;
}

TEST(PowerLawStrength, LogarithmicCaseMatchesClosedForm) {
    const crushprob::power_law_strength<double> s(0.5, -1.0, 2.0, 50.0);
    EXPECT_NEAR(s.cdf(10.0), 0.5 * std::log(5.0), 1e-15);
    EXPECT_NEAR(s.survival(10.0), 0.5 * std::log(5.0), 1e-15);
    EXPECT_NEAR(s.mass(), 0.5 * std::log(25.0), 1e-15);
    EXPECT_NEAR(s.quantile(0.5), 10.0, 1e-13);  // the geometric midpoint
}

TEST(PowerLawStrength, CdfIsIntegralOfPdf) {
    expect_cdf_is_integral(eq3<mp>(), {160, 161, 200, 400, 639, 640});
    expect_cdf_is_integral(crushprob::power_law_strength<mp>(mp(3), mp(-1), mp(1), mp(8)),
                           {1, 2, 7.5, 8});
    // From 0 (the branch without a logarithm); the first panel starts at 1e-3
    // because Φ^{1.5} is not smooth enough at 0 for 30-digit Gauss–Kronrod.
    expect_cdf_is_integral(crushprob::power_law_strength<mp>(mp(3), mp(1.5), mp(0), mp(8)),
                           {0.001, 0.5, 7.5, 8});
}

TEST(PowerLawStrength, QuantileRoundTrip) {
    expect_round_trip(eq3<double>(), {160, 161, 300, 600, 639.999}, {1e-12, 0.3, 0.7, 1 - 1e-9});
    EXPECT_EQ(eq3<double>().quantile(0), 160);
    EXPECT_EQ(eq3<double>().quantile(1), 640);
}

TEST(PowerLawStrength, OutsideSupport) {
    const auto s = eq3<double>();
    EXPECT_EQ(s.pdf(159.9), 0);
    EXPECT_EQ(s.pdf(640.1), 0);
    EXPECT_EQ(s.cdf(100), 0);
    EXPECT_EQ(s.cdf(inf), s.mass());
    EXPECT_EQ(s.survival(-inf), s.mass());
    EXPECT_EQ(s.survival(1000), 0);
    EXPECT_DOUBLE_EQ(s.pdf(400), 0.0395 / 20);
}

TEST(PowerLawStrength, RejectsBadInput) {
    using S = crushprob::power_law_strength<double>;
    EXPECT_INVALID(S(nan, -0.5, 160, 640), "k");
    EXPECT_INVALID(S(0, -0.5, 160, 640), "k");
    EXPECT_INVALID(S(-1, -0.5, 160, 640), "k");
    EXPECT_INVALID(S(inf, -0.5, 160, 640), "k");
    EXPECT_INVALID(S(1, nan, 160, 640), "exponent");
    EXPECT_INVALID(S(1, inf, 160, 640), "exponent");
    EXPECT_INVALID(S(1, -0.5, nan, 640), "min");
    EXPECT_INVALID(S(1, -0.5, -1, 640), "min");
    EXPECT_INVALID(S(1, -1, 0, 640), "min");  // ∫_0 Φ^{-1} diverges
    EXPECT_INVALID(S(1, -0.5, 160, nan), "max");
    EXPECT_INVALID(S(1, -0.5, 160, inf), "max");
    EXPECT_INVALID(S(1, -0.5, 640, 160), "max");
    EXPECT_INVALID(S(1, -0.5, 160, 160), "max");
    EXPECT_INVALID(S(1e-320, -3, 160, 640), "k");  // mass underflows: zero mass
    EXPECT_INVALID(S(1, 400, 160, 640), "k");        // mass overflows
    const auto s = eq3<double>();
    EXPECT_INVALID(s.pdf(nan), "phi");
    EXPECT_INVALID(s.cdf(nan), "phi");
    EXPECT_INVALID(s.survival(nan), "phi");
    EXPECT_INVALID(s.quantile(nan), "p");
    EXPECT_INVALID(s.quantile(-0.1), "p");
    EXPECT_INVALID(s.quantile(1.1), "p");
    EXPECT_INVALID(s.quantile(inf), "p");
}

// ------------------------------------------------------------------ Weibull

TEST(WeibullStrength, DoubleAgreesWithFiftyDigits) {
    for (double shape : {0.7, 1.0, 2.0, 9.5}) {
        const crushprob::weibull_strength<double> d(shape, 300.0);
        const crushprob::weibull_strength<mp> m{mp(shape), mp(300.0)};
        // Up to where the survival e^{-(Φ/λ)^m} reaches about 1e-300.
        std::vector<double> phis{-1, 0, 1e-10, 1, 100, 299, 300, 301, 600};
        const double deep = 300.0 * std::pow(690.0, 1 / shape);
        for (double f : {0.2, 0.5, 0.8, 0.95, 1.0}) phis.push_back(f * deep);
        expect_agreement(d, m, phis, probabilities);
    }
}

TEST(WeibullStrength, ClosedFormValues) {
    const crushprob::weibull_strength<double> s(2.0, 300.0);
    EXPECT_NEAR(s.survival(300), std::exp(-1.0), 1e-16);
    EXPECT_NEAR(s.cdf(150), 1 - std::exp(-0.25), 1e-16);
    EXPECT_NEAR(s.pdf(150), 2.0 / 300 * 0.5 * std::exp(-0.25), 1e-18);
    EXPECT_NEAR(s.quantile(1 - std::exp(-4.0)), 600, 1e-12);
    EXPECT_EQ(s.lower(), 0);
    EXPECT_TRUE(std::isinf(s.upper()));
    EXPECT_EQ(s.mass(), 1);
    EXPECT_EQ(crushprob::weibull_strength<double>(0.5, 1).pdf(0), inf);
    EXPECT_EQ(crushprob::weibull_strength<double>(1, 4).pdf(0), 0.25);
    EXPECT_EQ(crushprob::weibull_strength<double>(3, 4).pdf(0), 0);
}

TEST(WeibullStrength, CdfIsIntegralOfPdf) {
    expect_cdf_is_integral(crushprob::weibull_strength<mp>(mp(2), mp(300)), {0, 50, 300, 900, 1500});
    expect_cdf_is_integral(crushprob::weibull_strength<mp>(mp(0.7), mp(300)), {1, 50, 300, 3000});
}

TEST(WeibullStrength, QuantileRoundTrip) {
    const crushprob::weibull_strength<double> s(3.0, 300.0);
    expect_round_trip(s, {1, 100, 300, 700}, {1e-12, 0.3, 0.7, 0.999});
}

TEST(WeibullStrength, RejectsBadInput) {
    using S = crushprob::weibull_strength<double>;
    for (double bad : {nan, inf, -inf, 0.0, -2.0}) {
        EXPECT_INVALID(S(bad, 300), "shape");
        EXPECT_INVALID(S(2, bad), "scale");
    }
    const S s(2, 300);
    EXPECT_INVALID(s.pdf(nan), "phi");
    EXPECT_INVALID(s.cdf(nan), "phi");
    EXPECT_INVALID(s.survival(nan), "phi");
    for (double bad : {nan, -1e-300, 1 + 1e-15, inf}) EXPECT_INVALID(s.quantile(bad), "p");
}

// --------------------------------------- Weibull characteristic stress (size effect)

TEST(WeibullCharacteristicStress, IsWeibullWithSizeScaledStress) {
    using S = crushprob::weibull_characteristic_stress_strength<double>;
    EXPECT_EQ(S::dependence, strength_dependence::conditional_on_radius);
    const double m = 3.0;
    const double sigma0 = 40e6;
    const double r_ref = 1.5e-3;
    const S s(m, sigma0, r_ref);
    for (double r : {1e-3, 1.5e-3, 2e-3}) {
        // σ ~ Weibull(m, σ0 (R/R_ref)^{-3/m}) and Φ = 4σR².
        const double stress_scale = sigma0 * std::pow(r / r_ref, -3 / m);
        for (double sigma : {10e6, 40e6, 90e6}) {
            const double phi = 4 * sigma * r * r;
            const double z = std::pow(sigma / stress_scale, m);
            EXPECT_NEAR(s.cdf(phi, r), -std::expm1(-z), 1e-15);
            EXPECT_NEAR(s.survival(phi, r) / std::exp(-z), 1.0, 1e-14);
            // h(Φ|R) dΦ = (stress pdf) dσ with dΦ/dσ = 4R².
            const double stress_pdf = m / stress_scale * std::pow(sigma / stress_scale, m - 1) * std::exp(-z);
            EXPECT_NEAR(s.pdf(phi, r) * 4 * r * r / stress_pdf, 1.0, 1e-14);
        }
        EXPECT_EQ(s.lower(r), 0);
        EXPECT_TRUE(std::isinf(s.upper(r)));
        EXPECT_EQ(s.mass(r), 1);
    }
    // The size effect: doubling R multiplies the strength scale by 4 · 2^{-3/m}.
    EXPECT_NEAR(s.scale(2e-3) / s.scale(1e-3), 4 * std::pow(2.0, -1.0), 1e-15);
    EXPECT_NEAR(s.scale(r_ref), 4 * sigma0 * r_ref * r_ref, 1e-9);
}

TEST(WeibullCharacteristicStress, DoubleAgreesWithFiftyDigits) {
    const crushprob::weibull_characteristic_stress_strength<double> d(2.5, 40e6, 1.5e-3);
    const crushprob::weibull_characteristic_stress_strength<mp> m(mp(2.5), mp(40e6), mp(1.5e-3));
    for (double r : {1e-3, 1.3e-3, 2e-3, 0.1}) {
        const double lambda = d.scale(r);
        EXPECT_LE(relative_error(lambda, m.scale(mp(r))), 1e-14);
        for (double f : {0.0, 1e-9, 0.3, 1.0, 2.0, 6.0, 12.0, 13.5}) {
            const double phi = f * lambda;
            EXPECT_LE(relative_error(d.pdf(phi, r), m.pdf(mp(phi), mp(r))), 1e-13);
            EXPECT_LE(relative_error(d.cdf(phi, r), m.cdf(mp(phi), mp(r))), 1e-13);
            EXPECT_LE(relative_error(d.survival(phi, r), m.survival(mp(phi), mp(r))), 1e-13);
        }
        for (double p : probabilities)
            EXPECT_LE(relative_error(d.quantile(p, r), m.quantile(mp(p), mp(r))), 1e-13);
    }
}

TEST(WeibullCharacteristicStress, CdfIsIntegralOfPdfAtEachRadius) {
    const crushprob::weibull_characteristic_stress_strength<mp> m(mp(2.5), mp(40e6), mp(1.5e-3));
    for (double r : {1e-3, 2e-3}) {
        const mp radius(r);
        const mp lambda = m.scale(radius);
        // Panels clear of 0, where Φ^{1.5} defeats 30-digit Gauss–Kronrod.
        for (double f : {0.05, 1.0, 2.5}) {
            const mp a = mp(f) * lambda;
            const mp b = mp(f + 0.5) * lambda;
            const mp area = integrate([&](const mp& phi) { return m.pdf(phi, radius); }, a, b);
            EXPECT_LT(static_cast<double>(abs((m.cdf(b, radius) - m.cdf(a, radius) - area) / area)), 1e-28);
            EXPECT_LT(static_cast<double>(abs((m.survival(a, radius) - m.survival(b, radius) - area) / area)),
                      1e-28);
        }
    }
}

TEST(StrengthModels, LongDoubleAgreesWithFiftyDigits) {
    using ld = long double;
    const ld tolerance = 1e-16L;
    auto close = [&](ld x, const mp& ref) {
        return static_cast<ld>(abs((mp(x) - ref) / ref)) <= tolerance;
    };
    const auto pl = eq3<ld>();
    const auto plm = eq3<mp>();
    const crushprob::weibull_strength<ld> w(2.0L, 300.0L);
    const crushprob::weibull_strength<mp> wm{mp(2.0L), mp(300.0L)};
    const crushprob::lognormal_strength<ld> ln(5.7L, 0.3L);
    const crushprob::lognormal_strength<mp> lnm{mp(5.7L), mp(0.3L)};
    const crushprob::weibull_characteristic_stress_strength<ld> wc(3.0L, 40e6L, 1.5e-3L);
    const crushprob::weibull_characteristic_stress_strength<mp> wcm(mp(3.0L), mp(40e6L), mp(1.5e-3L));
    for (ld phi : {170.0L, 300.0L, 639.0L}) {
        EXPECT_TRUE(close(pl.survival(phi), plm.survival(mp(phi)))) << phi;
        EXPECT_TRUE(close(w.survival(phi), wm.survival(mp(phi)))) << phi;
        EXPECT_TRUE(close(w.pdf(phi), wm.pdf(mp(phi)))) << phi;
        EXPECT_TRUE(close(ln.cdf(phi), lnm.cdf(mp(phi)))) << phi;
        EXPECT_TRUE(close(wc.survival(phi, 1e-3L), wcm.survival(mp(phi), mp(1e-3L)))) << phi;
    }
    for (ld p : {1e-10L, 0.3L, 0.9L}) {
        EXPECT_TRUE(close(pl.quantile(p), plm.quantile(mp(p)))) << p;
        EXPECT_TRUE(close(w.quantile(p), wm.quantile(mp(p)))) << p;
        EXPECT_TRUE(close(ln.quantile(p), lnm.quantile(mp(p)))) << p;
    }
    const crushprob::characteristic_stress_strength<ld> cs(40e6L);
    EXPECT_TRUE(close(cs.strength(1.3e-3L), mp(4) * mp(40e6L) * mp(1.3e-3L) * mp(1.3e-3L)));
    const crushprob::uniform_strength<ld> u(160.0L, 640.0L);
    EXPECT_EQ(u.cdf(280.0L), 0.25L);
}

TEST(WeibullCharacteristicStress, RejectsBadInput) {
    using S = crushprob::weibull_characteristic_stress_strength<double>;
    for (double bad : {nan, inf, 0.0, -1.0}) {
        EXPECT_INVALID(S(bad, 40e6, 1e-3), "shape");
        EXPECT_INVALID(S(3, bad, 1e-3), "sigma0");
        EXPECT_INVALID(S(3, 40e6, bad), "reference_radius");
    }
    const S s(3, 40e6, 1e-3);
    for (double bad : {nan, inf, 0.0, -1e-3}) {
        EXPECT_INVALID(s.pdf(100, bad), "R");
        EXPECT_INVALID(s.cdf(100, bad), "R");
        EXPECT_INVALID(s.survival(100, bad), "R");
        EXPECT_INVALID(s.quantile(0.5, bad), "R");
        EXPECT_INVALID(s.scale(bad), "R");
        EXPECT_INVALID(s.lower(bad), "R");
        EXPECT_INVALID(s.upper(bad), "R");
        EXPECT_INVALID(s.mass(bad), "R");
    }
    EXPECT_INVALID(s.pdf(nan, 1e-3), "phi");
    EXPECT_INVALID(s.cdf(nan, 1e-3), "phi");
    EXPECT_INVALID(s.survival(nan, 1e-3), "phi");
    EXPECT_INVALID(s.quantile(nan, 1e-3), "p");
    EXPECT_INVALID(s.quantile(2, 1e-3), "p");
}

// ------------------------------------- characteristic stress and the paper's Eq. 9

TEST(CharacteristicStress, Eq14) {
    using S = crushprob::characteristic_stress_strength<double>;
    EXPECT_EQ(S::dependence, strength_dependence::deterministic_given_radius);
    const S s(40e6);
    // Φ = σ D²: a 2 mm grain at 40 MPa crushes at 160 N, a 4 mm one at 640 N.
    EXPECT_NEAR(s.strength(1e-3), 160, 1e-12);
    EXPECT_NEAR(s.strength(2e-3), 640, 1e-12);
    const crushprob::characteristic_stress_strength<mp> m{mp(40e6)};
    for (double r : {1e-6, 1e-3, 1.7e-3, 1.0})
        EXPECT_LE(relative_error(s.strength(r), m.strength(mp(r))), 1e-15);
}

TEST(CharacteristicStress, RejectsBadInput) {
    using S = crushprob::characteristic_stress_strength<double>;
    for (double bad : {nan, inf, 0.0, -40e6}) EXPECT_INVALID(S(bad), "sigma");
    const S s(40e6);
    for (double bad : {nan, inf, 0.0, -1e-3}) EXPECT_INVALID(s.strength(bad), "R");
}

TEST(Eq9, UniformDiametersAtOneStressGiveTheInverseSquareRootLaw) {
    // D uniform in [2, 4] mm and Φ = σD² with σ = 40 MPa: h(Φ) = 1/(2(Dmax-Dmin)√(σΦ)).
    const double sigma = 40e6;
    const double d_min = 2e-3;
    const double d_max = 4e-3;
    const double k = 1 / (2 * (d_max - d_min) * std::sqrt(sigma));
    EXPECT_NEAR(k, 0.0395, 0.5e-4);  // the printed prefactor, to its three digits
    const crushprob::power_law_strength<double> law(k, -0.5, sigma * d_min * d_min,
                                                    sigma * d_max * d_max);
    EXPECT_NEAR(law.mass(), 1.0, 1e-14);
    const crushprob::characteristic_stress_strength<double> strength(sigma);
    const crushprob::uniform_radius<double> size(d_min / 2, d_max / 2);
    for (double i : {0.0, 1e-9, 0.1, 0.37, 0.5, 0.8, 1 - 1e-9, 1.0}) {
        const double r = size.radius(i);
        const double phi = strength.strength(r);
        // Φ(R) is increasing, so P(Φ <= Φ(R)) = P(I_R <= I).
        EXPECT_NEAR(law.cdf(phi), size.cdf(i), 1e-14);
        // Change of variables: h(Φ) dΦ/dI = k(I), dΦ/dI = 8σR (Rmax - Rmin).
        const double dphi_di = 8 * sigma * r * (size.radius_max() - size.radius_min());
        EXPECT_NEAR(law.pdf(phi) * dphi_di, size.pdf(i), 1e-13);
    }
    for (double p : {0.0, 1e-6, 0.25, 0.5, 0.9, 1.0})
        EXPECT_NEAR(law.quantile(p) / strength.strength(size.radius(size.quantile(p))), 1.0, 1e-14);
}

// ------------------------------------------------------------------ uniform

TEST(UniformStrength, ValuesAndAgreement) {
    const crushprob::uniform_strength<double> d(160, 640);
    const crushprob::uniform_strength<mp> m{mp(160), mp(640)};
    EXPECT_DOUBLE_EQ(d.pdf(300), 1.0 / 480);
    EXPECT_DOUBLE_EQ(d.cdf(280), 0.25);
    EXPECT_DOUBLE_EQ(d.survival(280), 0.75);
    EXPECT_DOUBLE_EQ(d.quantile(0.75), 520);
    EXPECT_EQ(d.quantile(1), 640);
    EXPECT_EQ(d.pdf(100), 0);
    expect_agreement(d, m, {0, 160, 160 + 1e-9, 300, 640 - 1e-12, 640, 700}, probabilities);
    expect_cdf_is_integral(m, {160, 200, 639, 640});
    expect_round_trip(d, {161, 300, 639.99}, {1e-12, 0.4, 1 - 1e-12});
}

TEST(UniformStrength, RejectsBadInput) {
    using S = crushprob::uniform_strength<double>;
    EXPECT_INVALID(S(nan, 1), "min");
    EXPECT_INVALID(S(-1, 1), "min");
    EXPECT_INVALID(S(inf, 1), "min");
    EXPECT_INVALID(S(1, nan), "max");
    EXPECT_INVALID(S(1, inf), "max");
    EXPECT_INVALID(S(2, 1), "max");
    EXPECT_INVALID(S(1, 1), "max");
    const S s(1, 2);
    EXPECT_INVALID(s.pdf(nan), "phi");
    EXPECT_INVALID(s.cdf(nan), "phi");
    EXPECT_INVALID(s.survival(nan), "phi");
    EXPECT_INVALID(s.quantile(nan), "p");
    EXPECT_INVALID(s.quantile(-1), "p");
}

// ---------------------------------------------------------------- lognormal

TEST(LognormalStrength, ValuesAndAgreement) {
    const double mu = std::log(300.0);
    const double sd = 0.3;
    const crushprob::lognormal_strength<double> d(mu, sd);
    const crushprob::lognormal_strength<mp> m{mp(mu), mp(sd)};
    EXPECT_NEAR(d.cdf(300), 0.5, 1e-15);
    EXPECT_NEAR(d.quantile(0.5), 300, 1e-12);
    // One standard deviation up: Q(1) = erfc(1/√2)/2.
    EXPECT_NEAR(d.survival(300 * std::exp(sd)), std::erfc(1 / std::sqrt(2.0)) / 2, 1e-15);
    std::vector<double> phis{-1, 0, 1e-300};
    for (double z : {-37.0, -20.0, -5.0, -1.0, 0.0, 0.5, 3.0, 10.0, 25.0, 37.0})
        phis.push_back(300 * std::exp(sd * z));
    expect_agreement(d, m, phis, probabilities);
    expect_cdf_is_integral(m, {30, 100, 300, 301, 900, 3000});
    expect_round_trip(d, {20, 100, 300, 1000, 2000}, {1e-200, 1e-10, 0.3, 0.99});
}

TEST(LognormalStrength, LogCdfMatches50DigitsWhereTheCdfUnderflows) {
    // ln H is what the log-space strength integral takes where P underflows: the
    // log of a subnormal or zero cdf put P of a fuzzed scene off by 2.9e-6 with
    // an estimate of 2e-8 (docs/reliability.md).
    const double mu = 7.8, sd = 0.3;
    const crushprob::lognormal_strength<double> d(mu, sd);
    const crushprob::lognormal_strength<mp> m{mp(mu), mp(sd)};
    for (double z : {-200.0, -60.0, -38.0, -37.5, -37.0, -20.0, -5.0, -1.0, 0.0, 1.0, 5.0, 9.0}) {
        const double phi = std::exp(mu + sd * z);
        const mp reference = log(m.cdf(mp(phi)));
        const double value = d.log_cdf(phi);
        EXPECT_LE(std::abs(value - static_cast<double>(reference)), 8 * DBL_EPSILON * std::max(1.0, std::abs(value)))
            << "z = " << z << ": " << value << " against " << static_cast<double>(reference);
    }
    EXPECT_EQ(d.log_cdf(0.0), -std::numeric_limits<double>::infinity());
    EXPECT_EQ(d.log_cdf(std::numeric_limits<double>::infinity()), 0.0);
    EXPECT_INVALID(d.log_cdf(nan), "phi");
}

TEST(LognormalStrength, RejectsBadInput) {
    using S = crushprob::lognormal_strength<double>;
    EXPECT_INVALID(S(nan, 1), "log_mean");
    EXPECT_INVALID(S(inf, 1), "log_mean");
    for (double bad : {nan, inf, 0.0, -1.0}) EXPECT_INVALID(S(1, bad), "log_sd");
    const S s(1, 1);
    EXPECT_INVALID(s.pdf(nan), "phi");
    EXPECT_INVALID(s.cdf(nan), "phi");
    EXPECT_INVALID(s.survival(nan), "phi");
    EXPECT_INVALID(s.quantile(nan), "p");
    EXPECT_INVALID(s.quantile(1.5), "p");
}

// ----------------------------------------------------------------- callable

// An exponential distribution of rate 1/100 N, as generic lambdas.
const auto exponential_pdf = [](auto phi) {
    using std::exp;
    return exp(-phi / 100) / 100;
};
const auto exponential_cdf = [](auto phi) { return -boost::math::expm1(-phi / 100); };
const auto exponential_survival = [](auto phi) {
    using std::exp;
    return exp(-phi / 100);
};

TEST(CallableStrength, WithSurvivalAgreesAtFiftyDigits) {
    const auto d = crushprob::make_callable_strength<double>(exponential_pdf, exponential_cdf,
                                                             exponential_survival, 0.0, inf);
    const auto m = crushprob::make_callable_strength<mp>(
        exponential_pdf, exponential_cdf, exponential_survival, mp(0), mp(inf));
    static_assert(decltype(d)::has_survival, "a survival callable was given");
    EXPECT_EQ(decltype(d)::dependence, strength_dependence::none);
    EXPECT_EQ(d.mass(), 1);
    EXPECT_NEAR(d.quantile(0.5), 100 * std::log(2.0), 1e-12);
    // Deep in the tail the survival callable keeps its digits.
    EXPECT_NEAR(d.survival(60000) / std::exp(-600.0), 1.0, 1e-13);
    const std::vector<double> ps{1e-300, 1e-15, 1e-8, 0.1, 0.5, 0.9, 1 - 1e-9, 1 - 1e-15};
    expect_agreement(d, m, {-1, 0, 1e-8, 50, 100, 3000, 60000}, ps, 1e-12);
    expect_cdf_is_integral(m, {0, 50, 400});
    expect_round_trip(d, {1e-6, 1, 100, 2000}, {1e-12, 0.3, 0.999999});
    EXPECT_EQ(d.quantile(0), 0);
    EXPECT_TRUE(std::isinf(d.quantile(1)));
}

TEST(CallableStrength, WithoutSurvivalIsMassMinusCdf) {
    // Eq. 3 again, through callables on a finite support.
    const auto pdf = [](double phi) { return 0.0395 / std::sqrt(phi); };
    const auto cdf = [](double phi) { return 0.079 * (std::sqrt(phi) - std::sqrt(160.0)); };
    const auto s = crushprob::make_callable_strength<double>(pdf, cdf, 160.0, 640.0);
    static_assert(!decltype(s)::has_survival, "no survival callable was given");
    const auto reference = eq3<double>();
    EXPECT_NEAR(s.mass(), reference.mass(), 1e-15);
    for (double phi : {150.0, 160.0, 200.0, 400.0, 600.0, 640.0, 700.0}) {
        EXPECT_NEAR(s.pdf(phi), reference.pdf(phi), 1e-17);
        EXPECT_NEAR(s.cdf(phi), reference.cdf(phi), 1e-15);
        EXPECT_NEAR(s.survival(phi), reference.survival(phi), 1e-15);
    }
    for (double p : {1e-9, 0.2, 0.5, 0.8, 1 - 1e-6})
        EXPECT_NEAR(s.quantile(p), reference.quantile(p), 1e-11);
    EXPECT_EQ(s.quantile(1), 640);
}

TEST(CallableStrength, RejectsBadInput) {
    const auto pdf = [](double) { return 1.0; };
    const auto cdf = [](double phi) { return phi; };
    const auto zero = [](double) { return 0.0; };
    EXPECT_INVALID(crushprob::make_callable_strength<double>(pdf, cdf, nan, 1.0), "lower");
    EXPECT_INVALID(crushprob::make_callable_strength<double>(pdf, cdf, -inf, 1.0), "lower");
    EXPECT_INVALID(crushprob::make_callable_strength<double>(pdf, cdf, -1.0, 1.0), "lower");
    EXPECT_INVALID(crushprob::make_callable_strength<double>(pdf, cdf, 0.0, nan), "upper");
    EXPECT_INVALID(crushprob::make_callable_strength<double>(pdf, cdf, 1.0, 1.0), "upper");
    EXPECT_INVALID(crushprob::make_callable_strength<double>(pdf, cdf, 2.0, 1.0), "upper");
    EXPECT_INVALID(crushprob::make_callable_strength<double>(pdf, zero, 0.0, 1.0), "cdf");
    EXPECT_INVALID(crushprob::make_callable_strength<double>(pdf, cdf, 0.0, inf), "cdf");
    EXPECT_INVALID(crushprob::make_callable_strength<double>(pdf, cdf, zero, 0.0, nan), "upper");
    const auto s = crushprob::make_callable_strength<double>(pdf, cdf, 0.0, 1.0);
    EXPECT_INVALID(s.pdf(nan), "phi");
    EXPECT_INVALID(s.cdf(nan), "phi");
    EXPECT_INVALID(s.survival(nan), "phi");
    EXPECT_INVALID(s.quantile(nan), "p");
    EXPECT_INVALID(s.quantile(-0.5), "p");
    EXPECT_INVALID(s.quantile(inf), "p");
}

}  // namespace
