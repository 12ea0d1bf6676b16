// Strengths whose cdf rises within a small part of the force's first panel
// (mean forces far above the strengths, or a narrow strength): the panels must
// see the rise (detail::strength_cuts, and Eq. 13's shared-node path declines
// such points). Found by fuzz_scene_curve (2026-12-21): an exponential force
// with a lognormal strength of median 2 N gave P = 1 − 1e-12 at F̄ = 3297 N for
// 1 − 6.6e-4, with an estimate of 1.4e-12; Eq. 13 with a Weibull of shape 1
// and radii to 0.4 m missed by a hundred times its estimate.
//
// The references are closed forms, independent of the quadrature: with the
// force pdf e^{−f} the survival is e^{−x}, so P = E[e^{−Φ/F̄}], the strength's
// Laplace transform at 1/F̄. A Weibull of shape 1 and scale λ gives
// P = 1/(1 + a), a = λ/F̄; of shape 2, P = 1 − a(√π/2) erfcx(a/2)
// (docs/theory.md § 5, "Strengths far below the mean force", Eq. 5.3), in
// 50 digits.

#include <crushprob/crushprob.hpp>

#include <boost/math/constants/constants.hpp>
#include <boost/math/special_functions/erf.hpp>
#include <boost/multiprecision/cpp_bin_float.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace {

using reference_real = boost::multiprecision::cpp_bin_float_50;
using namespace crushprob;

reference_real exact_log_p(double shape, double scale, double mean_force) {
    const reference_real a = reference_real(scale) / reference_real(mean_force);
    if (shape == 1) return -log1p(a);
    const reference_real half = a / 2;
    const reference_real erfcx = exp(half * half) * boost::math::erfc(half);
    return log1p(-a * boost::math::constants::root_pi<reference_real>() / 2 * erfcx);
}

auto exponential_force() { return power_exponential_force<double>(0, 0, 1, 0); }

evaluation_options<double> options(double tolerance) {
    evaluation_options<double> o;
    o.relative_tolerance = tolerance;
    return o;
}

TEST(NarrowStrength, WeibullFarBelowTheMeanForceMatchesItsLaplaceTransform) {
    for (double shape : {1.0, 2.0})
        for (double scale : {2.0, 0.05})
            for (double mean_force : {1.0, 30.0, 3297.4, 1e4, 1e7})
                for (double tolerance : {1e-6, 1e-9, 1e-12}) {
                    const auto scene = make_scene(exponential_force(), weibull_strength<double>(shape, scale));
                    const auto r = crush_probability(scene, mean_force, options(tolerance));
                    const double error =
                        static_cast<double>(abs(reference_real(r.log_value) - exact_log_p(shape, scale, mean_force)));
                    EXPECT_LE(error, r.rel_error) << "shape " << shape << ", scale " << scale << ", F " << mean_force
                                                  << ", tol " << tolerance;
                    EXPECT_LE(r.rel_error, tolerance) << "shape " << shape << ", F " << mean_force;
                }
}

// The same Weibull of shape 1 as a user's callables, unbounded above: its
// quantiles are root searches of the callable cdf.
TEST(NarrowStrength, CallableStrengthUnboundedAboveMatchesItsLaplaceTransform) {
    const double scale = 2.0;
    const auto strength = make_callable_strength<double>(
        [scale](double phi) { return std::exp(-phi / scale) / scale; },
        [scale](double phi) { return -std::expm1(-phi / scale); }, 0.0, std::numeric_limits<double>::infinity());
    const auto scene = make_scene(exponential_force(), strength);
    for (double mean_force : {1.0, 30.0, 3297.4, 1e4, 1e7})
        for (double tolerance : {1e-6, 1e-9, 1e-12}) {
            const auto r = crush_probability(scene, mean_force, options(tolerance));
            const double error = static_cast<double>(abs(reference_real(r.log_value) - exact_log_p(1, scale, mean_force)));
            EXPECT_LE(error, r.rel_error) << "F " << mean_force << ", tol " << tolerance;
        }
}

// A lognormal strength: no closed form of its Laplace transform, so the double
// results at every tolerance must agree with the tightest within their
// estimates, and P must fall short of one by about E[Φ]/F̄ (the first term of
// e^{−Φ/F̄}), the size of what the unresolved rise dropped.
TEST(NarrowStrength, LognormalFarBelowTheMeanForceAgreesAcrossTolerances) {
    const double log_mean = 0.7, log_sd = 0.4;
    const auto scene = make_scene(exponential_force(), lognormal_strength<double>(log_mean, log_sd));
    const double mean_strength = std::exp(log_mean + log_sd * log_sd / 2);
    for (double mean_force : {3297.4260337046285, 1e4, 1e6}) {
        const auto tight = crush_probability(scene, mean_force, options(1e-13));
        // −ln P = E[Φ]/F̄ − Var-order terms: within 1 % of the first term here.
        EXPECT_NEAR(-tight.log_value / (mean_strength / mean_force), 1.0, 0.01) << mean_force;
        for (double tolerance : {1e-6, 1e-9, 1e-12}) {
            const auto r = crush_probability(scene, mean_force, options(tolerance));
            EXPECT_LE(std::abs(r.log_value - tight.log_value), r.rel_error + tight.rel_error)
                << "F " << mean_force << ", tol " << tolerance;
        }
    }
}

// Eq. 13 with Eq. 11's force and a Weibull of shape 1 per size over radii of
// 1 mm to 0.4 m: the shared-node path stepped over the rise at F̄ = 522 N.
// Against the 50-digit adaptive nest (tolerance 1e-16, below the fast paths'
// floor: the algorithm the quantile cuts make honest, checked above).
TEST(NarrowStrength, Eq13WithAWideSizeRangeAgreesWithTheAdaptiveNest) {
    auto make = [](auto zero) {
        using Real = decltype(zero);
        return make_scene(two_regime_force<Real>(Real(0.74), Real(0.4), Real(0.34), Real(20.3), Real(-4.67),
                                                 Real(-41.6), Real(0.9)),
                          weibull_characteristic_stress_strength<Real>(Real(1), Real(40e6), Real(0.5e-3)),
                          uniform_radius<Real>(Real(1e-3), Real(4e-1)));
    };
    const auto scene = make(0.0);
    const auto reference_scene = make(reference_real(0));
    const double mean_force = 522.54152136029529;
    evaluation_options<reference_real> reference_options;
    reference_options.relative_tolerance = reference_real(1e-16);
    const auto reference = crush_probability(reference_scene, reference_real(mean_force), reference_options);
    ASSERT_LT(static_cast<double>(reference.rel_error), 1e-15);
    for (double tolerance : {1e-4, 1e-6, 1e-9}) {
        const auto r = crush_probability(scene, mean_force, options(tolerance));
        const double error = static_cast<double>(abs(reference_real(r.log_value) - reference.log_value));
        EXPECT_LE(error, r.rel_error + static_cast<double>(reference.rel_error)) << "tol " << tolerance;
    }
}

}  // namespace
