// The size-nested path of Eq. 13 with Eq. 11's force and a Weibull strength
// (shared_tail_nest.hpp, detail::shared_tail_probability): the strength
// integrals at the size nodes share their nodes above the regime break. Its
// inlined exp and Weibull cdf are checked against 50 digits; its strength
// integral at one radius and its P(F̄) against the adaptive path run in
// cpp_bin_float_50 (below the shared path's tolerance floor, so an independent
// algorithm), including scenes that reach its special cases (no Gaussian
// regime, the break below f = 0 for part of the radii, a non-integer and a steep
// shape, a shape above its ceiling, which the adaptive nest takes, a normalised
// force, a strength independent of size); and it must not allocate.

#include <crushprob/shared_tail_nest.hpp>
#include <crushprob/core/compensated_sum.hpp>
#include <crushprob/force/two_regime.hpp>
#include <crushprob/probability.hpp>
#include <crushprob/size/uniform_radius.hpp>
#include <crushprob/strength/weibull.hpp>
#include <crushprob/strength/weibull_characteristic_stress.hpp>

#include <crushprob_allocation_counter.hpp>
#include <crushprob_test_support.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

using crushprob_test::allocations;

using crushprob_test::in_sanitizer_sample;
using crushprob_test::reference_real;

namespace {

constexpr double epsilon = 2.220446049250313e-16;

using crushprob_test::options;
using crushprob_test::true_error;

/// Eq. 11's parameters; the paper's by default.
struct two_regime_parameters {
    double A1 = 0.74, mu = 0.40, sigma = 0.34, A2 = 20.3, B2 = -4.67, theta_deg = -41.6, u_break = 0.9;
    bool normalised = false;
    template <class Real>
    crushprob::two_regime_force<Real> make() const {
        const crushprob::two_regime_force<Real> f{Real(A1), Real(mu),        Real(sigma),  Real(A2),
                                                  Real(B2), Real(theta_deg), Real(u_break)};
        return normalised ? f.normalised() : f;
    }
};

/// A scene of Eq. 11 with the size-scaled Weibull (shape m, σ0, R_ref = 1.5 mm)
/// over uniform radii in [1, 2] mm.
struct eq13_case {
    std::string name;
    two_regime_parameters force;
    double shape = 3, sigma0 = 40e6;
    template <class Real>
    auto make() const {
        return crushprob::make_scene(force.make<Real>(),
                                     crushprob::weibull_characteristic_stress_strength<Real>(Real(shape), Real(sigma0),
                                                                                             Real(1.5e-3)),
                                     crushprob::uniform_radius<Real>(Real(1e-3), Real(2e-3)));
    }
};

std::vector<eq13_case> cases() {
    std::vector<eq13_case> out;
    out.push_back({"paper", {}, 3, 40e6});
    two_regime_parameters normalised;
    normalised.normalised = true;
    out.push_back({"normalised", normalised, 3, 40e6});
    two_regime_parameters exponential_only;
    exponential_only.A1 = 0;
    out.push_back({"no Gaussian regime", exponential_only, 3, 40e6});
    // θ = +30°: u = f cos θ + I/2 starts above u_break = 0.3 for I > 0.6, where
    // the break lies below f = 0 and every force is in the exponential regime.
    two_regime_parameters rising;
    rising.theta_deg = 30;
    rising.u_break = 0.3;
    out.push_back({"break below f = 0 for I > 0.6", rising, 3, 40e6});
    out.push_back({"non-integer shape 2.5", {}, 2.5, 40e6});
    out.push_back({"steep shape 9", {}, 9, 40e6});
    out.push_back({"shape 12, above the shared path's ceiling: the adaptive nest", {}, 12, 40e6});
    out.push_back({"weak grains, sigma0 = 4 MPa", {}, 3, 4e6});
    return out;
}

const double tolerances[] = {1e-4, 1e-6, 1e-7, 1e-9, 1e-10, 1e-12};

/// The estimate bounds the true error, and the true error meets the tolerance
/// (or the rounding floor of the estimate where that is larger).
template <class Scene>
void expect_honest(const Scene& scene, const reference_real& log_reference, double f, const std::string& what) {
    for (double tol : tolerances) {
        const auto r = crush_probability(scene, f, options(tol));
        const double truth = true_error(r, log_reference);
        EXPECT_LE(truth, r.rel_error) << what << ", F = " << f << ", tol = " << tol << ", ln P = " << r.log_value;
        EXPECT_LE(truth, std::max(tol, r.rel_error)) << what << ", F = " << f << ", tol = " << tol;
        EXPECT_LE(r.rel_error, std::max(tol, 65 * epsilon * (1 + std::abs(r.log_value))))
            << what << ", F = " << f << ", tol = " << tol << ": the estimate exceeds the tolerance";
    }
}

}  // namespace

TEST(SharedTailNest, InnerExpIsWithinTwoUlpsOfFiftyDigits) {
    double worst = 0;
    for (int k = 0; k <= 20000; ++k) {
        const double x = -700 + 1400.0 * k / 20000 + 1e-7 * (k % 13);
        const reference_real exact = exp(reference_real(x));
        const double got = crushprob::detail::inner_exp(x);
        worst = std::max(worst, static_cast<double>(abs((reference_real(got) - exact) / exact)));
    }
    EXPECT_LT(worst, 2 * epsilon);
    EXPECT_EQ(crushprob::detail::inner_exp(-800.0), std::exp(-800.0));
    EXPECT_EQ(crushprob::detail::inner_exp(0.0), 1.0);
}

TEST(SharedTailNest, WeibullCdfOfTheHazardIsWithinTwoUlpsOfFiftyDigits) {
    double worst = 0;
    for (int k = 0; k <= 20000; ++k) {
        const double h = std::exp(-42 + 46.0 * k / 20000);  // 6e-19 … 55, across both forms and the cut at 1/2
        const reference_real exact = -expm1(-reference_real(h));
        const double got = crushprob::detail::weibull_cdf_of_hazard(h);
        worst = std::max(worst, static_cast<double>(abs((reference_real(got) - exact) / exact)));
    }
    EXPECT_LT(worst, 2 * epsilon);
    EXPECT_EQ(crushprob::detail::weibull_cdf_of_hazard(0.0), 0.0);
    EXPECT_EQ(crushprob::detail::weibull_cdf_of_hazard(100.0), 1.0);
}

// The node loops' forms, which vectorise, give the scalar forms' values
// exactly: across the series' cut at h = 1/2, where 1 − e^{−h} rounds to 1, for
// hazards past 700 and overflowed ones, and where an exponent leaves ±700 (the
// C library's exp).
TEST(SharedTailNest, NodeLoopsGiveTheScalarFormsExactly) {
    using namespace crushprob::detail;
    std::array<double, 31> hazards{};
    for (std::size_t i = 0; i < hazards.size(); ++i) hazards[i] = std::exp(-30.0 + 37.0 * double(i) / 30);  // 9e-14 … 1100
    auto cdfs = hazards;
    weibull_cdfs_of_rising_hazards(cdfs);
    for (std::size_t i = 0; i < hazards.size(); ++i)
        EXPECT_EQ(cdfs[i], weibull_cdf_of_hazard(hazards[i])) << "h = " << hazards[i];
    // Overflowed hazards, as (x r)^m gives far out: 1, as the scalar form.
    std::array<double, 3> huge{1e300, std::numeric_limits<double>::max(), std::numeric_limits<double>::infinity()};
    weibull_cdfs_of_rising_hazards(huge);
    for (double v : huge) EXPECT_EQ(v, 1.0);
    EXPECT_EQ(weibull_cdf_of_hazard(std::numeric_limits<double>::infinity()), 1.0);

    const weibull_cdf_in_force<double> cdf(250.0, 40.0, 3.0);
    std::array<double, 31> t{}, from_nodes{};
    for (std::size_t i = 0; i < t.size(); ++i) t[i] = 0.05 * double(i);
    cdf.hazards_at(0.3, t.data(), from_nodes);
    for (std::size_t i = 0; i < t.size(); ++i) EXPECT_EQ(from_nodes[i], cdf.hazard(0.3 + t[i]));

    // Around saturation: the loop's 1 from saturated_hazard on is the rounded
    // 1 − e^{−h} of the scalar form, and the scalar form's 1 the rounded 1 − e^{−h}.
    std::array<double, 31> near_saturation{};
    for (std::size_t i = 0; i < near_saturation.size(); ++i) near_saturation[i] = 30.0 + 0.5 * double(i);  // 30 … 45
    auto saturated = near_saturation;
    weibull_cdfs_of_rising_hazards(saturated);
    for (std::size_t i = 0; i < near_saturation.size(); ++i) {
        const double h = near_saturation[i];
        EXPECT_EQ(saturated[i], weibull_cdf_of_hazard(h)) << "h = " << h;
        EXPECT_EQ(saturated[i], 1 - inner_exp(-h)) << "h = " << h;
    }
    for (double h : {saturated_hazard, 100.0, 700.0}) EXPECT_EQ(1 - std::exp(-h), 1.0) << "h = " << h;

    for (double shift : {0.0, -650.0, 650.0}) {
        std::array<double, 15> exponents{};
        for (std::size_t i = 0; i < exponents.size(); ++i) exponents[i] = shift - 70 + 10.0 * double(i);
        auto exps = exponents;
        inner_exps(exps);
        for (std::size_t i = 0; i < exponents.size(); ++i)
            EXPECT_EQ(exps[i], inner_exp(exponents[i])) << "x = " << exponents[i];
        if (shift != 0) continue;
        // Bounds the caller knows skip the check and give the same values.
        auto unchecked = exponents;
        inner_exps(unchecked, true);
        for (std::size_t i = 0; i < exponents.size(); ++i)
            EXPECT_EQ(unchecked[i], inner_exp(exponents[i])) << "x = " << exponents[i];
    }
}

// The loops' ends come from a bisection over the rising hazards: it must count
// as a scan does, for every crossing (none, all, each index between), with values
// equal to the bound counted only where inclusive, at the panels' sizes.
template <std::size_t N>
void expect_bisection_counts_as_a_scan() {
    using crushprob::detail::count_rising_below;
    for (std::size_t crossing = 0; crossing <= N; ++crossing)
        for (double at_bound : {0.0, 1.0}) {
            std::array<double, N> values{};
            for (std::size_t i = 0; i < N; ++i) {
                if (i < crossing) values[i] = 0.1 * double(i + 1) / double(N);
                else if (i == crossing) values[i] = at_bound == 1 ? 0.5 : 1.0;
                else values[i] = 1.0 + double(i);
            }
            for (bool inclusive : {true, false}) {
                std::size_t scanned = 0;
                while (scanned < N && (inclusive ? values[scanned] <= 0.5 : values[scanned] < 0.5)) ++scanned;
                EXPECT_EQ(count_rising_below(values, 0.5, inclusive), scanned)
                    << "N = " << N << ", crossing = " << crossing << ", inclusive = " << inclusive;
            }
        }
}
TEST(SharedTailNest, BisectionOfRisingHazardsCountsAsAScan) {
    expect_bisection_counts_as_a_scan<1>();
    expect_bisection_counts_as_a_scan<13>();
    expect_bisection_counts_as_a_scan<17>();
    expect_bisection_counts_as_a_scan<31>();
    expect_bisection_counts_as_a_scan<32>();
}

// Below the break a panel's values are formed in loops (values_at), which skip
// the exponentials' range check where the panel's ends bound the concave
// exponent: they must be the scalar forms' values, on panels inside the range,
// across −700 (the C library's exponential then) and above +700.
TEST(SharedTailNest, GaussianRegimeLoopsGiveTheScalarFormsExactly) {
    using namespace crushprob::detail;
    const weibull_cdf_in_force<double> cdf(250.0, 40.0, 3.0);
    for (double log_gauss : {-0.2, 690.0, 705.0})
        for (double width : {0.5, 10.0, 60.0}) {
            const gaussian_regime_integrand<double, weibull_cdf_in_force<double>> f{0.75, 0.1, 0.4, 1 / 0.34,
                                                                                  log_gauss, cdf};
            std::array<double, 31> x{}, values{};
            const auto& rule = kronrod_rule<double, 31>::get();
            for (std::size_t i = 0; i < x.size(); ++i) x[i] = panel_abscissa(0.0, width, rule.node[i]);
            f.values_at(x, values);
            for (std::size_t i = 0; i < x.size(); ++i)
                EXPECT_EQ(values[i], inner_exp(f.exponent(x[i])) * cdf(x[i]))
                    << "log_gauss = " << log_gauss << ", width = " << width << ", x = " << x[i];
        }
}

// The shared-tail path multiplies the whole exponential regime of a radius index
// by this one factor, so its rounding is a bias of every Eq. 13 point; formed as
// e^{ln A2 + B2 u − s} in double it was 1.3 ulp low at the paper's break and off
// by about |ln A2 + B2 u − s|/2 ulp in general.
TEST(SharedTailNest, ExponentialRegimeFactorIsWithinOneUlpOfFiftyDigits) {
    double worst = 0;
    for (double A2 : {0.013, 1.0, 20.3, 977.0})
        for (double B2 : {-0.37, -4.67, -41.3}) {
            const crushprob::detail::two_regime_terms<double> terms(0.74, 0.40, 0.34, A2, B2, -41.6, 0.9);
            for (double log_scale : {0.0, -3.71, 12.9})
                for (int k = 0; k <= 400; ++k) {
                    const double u = -3 + 8.0 * k / 400 + 1e-9 * (k % 7);
                    const reference_real exact =
                        reference_real(A2) * exp(reference_real(B2) * reference_real(u) - reference_real(log_scale));
                    const double got = terms.exponential_density(u, log_scale);
                    worst = std::max(worst, static_cast<double>(abs((reference_real(got) - exact) / exact)));
                }
        }
    EXPECT_LT(worst, epsilon);
    const crushprob::detail::two_regime_terms<double> no_tail(0.74, 0.40, 0.34, 0.0, -4.67, -41.6, 0.9);
    EXPECT_EQ(no_tail.exponential_density(0.9, 0.0), 0.0);
    // Past the range of a double: 0 below it (the log-space form), ∞ above it.
    const crushprob::detail::two_regime_terms<double> paper(0.74, 0.40, 0.34, 20.3, -4.67, -41.6, 0.9);
    EXPECT_EQ(paper.exponential_density(400.0, 0.0), 0.0);
    EXPECT_EQ(paper.exponential_density(-400.0, 0.0), std::numeric_limits<double>::infinity());
}

TEST(SharedTailNest, StrengthIntegralAtOneRadiusMatchesTheAdaptivePathInFiftyDigits) {
    // The shared nodes' integral ∫ g(x | I) H(x F̄ | R) dx at single radius indices,
    // against the adaptive by-parts integral of the same models in 50 digits.
    using namespace crushprob::detail;
    const auto force = two_regime_parameters{}.make<double>();
    const auto force50 = two_regime_parameters{}.make<reference_real>();
    const crushprob::weibull_characteristic_stress_strength<double> strength(3, 40e6, 1.5e-3);
    const crushprob::weibull_characteristic_stress_strength<reference_real> strength50(3, 40e6, reference_real("1.5e-3"));
    const auto& terms = force.terms();
    const double beta = -terms.B2 * terms.cos_theta;
    for (double f : {3.0, 30.0, 300.0}) {
        for (double index : {0.0, 0.3, 1.0}) {
            const double radius = 1e-3 + index * 1e-3;
            const weibull_cdf_in_force<double> cdf(f, strength.scale(radius), 3.0);
            const double tolerance = 2.5e-11;
            const double x_tail = force.break_point(index);
            const double end = shared_tail_end(beta, x_tail, cdf, 3.0, tolerance / 256, 700 / beta);
            shared_tail_nodes<double, 31> tail(beta, 8 / beta, end);
            shared_tail_sums<double> sums;
            (void)calibrate_shared_tail(tail, x_tail, cdf, tolerance / 8, sums);
            const auto fast = shared_tail_strength_integral<31>(terms, tail, index * terms.sin_theta, 0.0, cdf, 3.0, tolerance);
            ASSERT_TRUE(fast.converged) << "F = " << f << ", I = " << index;
            // The calibration's sums stand in for the panels exactly, and are
            // ignored once a panel has been split after them.
            const auto reused =
                shared_tail_strength_integral<31>(terms, tail, index * terms.sin_theta, 0.0, cdf, 3.0, tolerance, &sums);
            EXPECT_EQ(reused.value, fast.value);
            EXPECT_EQ(reused.error, fast.error);
            EXPECT_EQ(reused.evaluations + tail.panels * 31, fast.evaluations);
            auto split = tail;
            ASSERT_TRUE(split.split(0));
            const auto after_split =
                shared_tail_strength_integral<31>(terms, split, index * terms.sin_theta, 0.0, cdf, 3.0, tolerance, &sums);
            const auto fresh = shared_tail_strength_integral<31>(terms, split, index * terms.sin_theta, 0.0, cdf, 3.0, tolerance);
            EXPECT_EQ(after_split.value, fresh.value);
            EXPECT_EQ(after_split.evaluations, fresh.evaluations);

            const reference_real index50(index);
            const force_at<crushprob::two_regime_force<reference_real>, reference_real> g(force50, index50);
            const strength_at<crushprob::weibull_characteristic_stress_strength<reference_real>, reference_real> h(
                strength50, reference_real(reference_real("1e-3") + index50 * reference_real("1e-3")));
            const auto exact = strength_integral(g, h, reference_real(f), reference_real("1e-30"));
            const double truth = static_cast<double>(abs(reference_real(fast.value) / exp(exact.log_value) - 1));
            // The estimate at one radius leaves out the value's own rounding, which
            // the caller adds (integrand_rounding): a few ulp of the sums and
            // exponentials (2.1e-16 against an estimate of 1.3e-16 at F = 300, I = 0).
            EXPECT_LE(truth, fast.error / fast.value + 4 * epsilon) << "F = " << f << ", I = " << index;
            EXPECT_LE(fast.error / fast.value, tolerance) << "F = " << f << ", I = " << index;
            EXPECT_LT(truth, 1e-13) << "F = " << f << ", I = " << index;
        }
    }
}

TEST(SharedTailNest, ErrorEstimateBoundsTheTrueErrorAgainstFiftyDigits) {
    std::size_t k = 0;
    for (const auto& c : cases()) {
        const auto scene = c.make<double>();
        const auto scene50 = c.make<reference_real>();
        for (double f : {2.0, 40.0, 400.0}) {
            if (!in_sanitizer_sample(k++)) continue;
            const auto ref = crush_probability(scene50, reference_real(f), options(reference_real("1e-18")));
            expect_honest(scene, ref.log_value, f, c.name);
        }
    }
}

TEST(CompensatedSum, IsTheFiftyDigitSumRoundedOnce) {
    // 3000 terms of both signs over 30 orders of magnitude, as the panels of a
    // nest give: within half an ulp (plus the correction's own rounding) of the
    // 50-digit sum, where the plain sum is off by 3 ulps.
    crushprob::detail::compensated_sum<double> compensated;
    double plain = 0;
    reference_real exact = 0;
    unsigned state = 12345;
    for (int k = 0; k < 3000; ++k) {
        state = state * 1103515245u + 12345u;
        const double mantissa = 1 + (state >> 8) / 16777216.0;
        const double term = (k % 7 == 3 ? -0.5 : 1.0) * mantissa * std::ldexp(1.0, -static_cast<int>(state % 100));
        compensated.add(term);
        plain += term;
        exact += reference_real(term);
    }
    const double rounded = static_cast<double>(exact);
    EXPECT_LE(std::abs(compensated.value() - rounded), std::abs(rounded) * epsilon);
    EXPECT_GT(std::abs(plain - rounded), 2 * std::abs(rounded) * epsilon) << "the case must be one a plain sum gets wrong";
    // Cancellation: the big terms leave the small one exactly.
    crushprob::detail::compensated_sum<double> cancelling(1e16);
    for (double term : {1.0, -1e16, 1e-3}) cancelling.add(term);
    EXPECT_EQ(cancelling.value(), 1.001);
}

TEST(SharedTailNest, PaperSceneIsWithinOneEpsilonOfFiftyDigitsAtTightTolerances) {
    // Nested GSL quadrature reaches 2.2e-16 on the paper's scene; with the sums
    // of panels and of the Kronrod nodes in plain double this path gave 3.6e-16,
    // 4.0e-16 and 3.2e-16 at these points (compensated_sum.hpp).
    const eq13_case paper = cases().front();
    const auto scene = paper.make<double>();
    const auto scene50 = paper.make<reference_real>();
    for (double f : {40.0, 190.0, 250.0}) {
        const reference_real reference =
            crush_probability(scene50, reference_real(f), options(reference_real("1e-18"))).value;
        for (double tol : {1e-10, 1e-12}) {
            const auto r = crush_probability(scene, f, options(tol));
            const double error = static_cast<double>(abs(reference_real(r.value) / reference - 1));
            EXPECT_LE(error, epsilon) << "F = " << f << ", tol = " << tol << ", P = " << r.value;
        }
    }
}

TEST(SharedTailNest, SizeIndependentWeibullStrengthRunsThePathHonestly) {
    // Eq. 12's composition: Eq. 11 conditional on size, one Weibull strength for every size.
    auto make = [](auto zero) {
        using Real = decltype(zero);
        return crushprob::make_scene(two_regime_parameters{}.make<Real>(), crushprob::weibull_strength<Real>(Real(3), Real(300)),
                                     crushprob::uniform_radius<Real>(Real(1e-3), Real(2e-3)));
    };
    for (double f : {5.0, 50.0, 500.0}) {
        const auto ref = crush_probability(make(reference_real(0)), reference_real(f), options(reference_real("1e-18")));
        expect_honest(make(0.0), ref.log_value, f, "weibull_strength");
    }
}

TEST(SharedTailNest, TinyMeanForcesFallBackToTheAdaptivePathAndStayHonest) {
    // F̄ = 1e-100 N: H ≈ (xF̄/λ)³ is near 1e-306 and the values leave the range the
    // shared nodes accept; P is then the adaptive path's, in log space.
    const auto c = cases().front();
    for (double f : {1e-100, 1e-30}) {
        const auto ref = crush_probability(c.make<reference_real>(), reference_real(f), options(reference_real("1e-18")));
        for (double tol : {1e-6, 1e-10}) {
            const auto r = crush_probability(c.make<double>(), f, options(tol));
            ASSERT_TRUE(std::isfinite(r.log_value)) << f;
            EXPECT_LE(true_error(r, ref.log_value), r.rel_error) << "F = " << f << ", tol = " << tol;
        }
    }
}

TEST(SharedTailNest, FiftyDigitInstantiationRunsThePathAtDoubleTolerances) {
    // cpp_bin_float_50 at 1e-8 and 1e-12 takes the shared path (at or above its
    // floor of 1e-13), with Kronrod rules of 27 and 31 points formed in 50 digits;
    // the reference at 1e-18 does not.
    const auto c = cases().front();
    const auto scene50 = c.make<reference_real>();
    for (double f : {20.0, 200.0}) {
        const auto ref = crush_probability(scene50, reference_real(f), options(reference_real("1e-18")));
        for (const char* tolerance : {"1e-8", "1e-12"}) {
            const auto r = crush_probability(scene50, reference_real(f), options(reference_real(tolerance)));
            const reference_real truth = abs(r.log_value - ref.log_value);
            EXPECT_LE(static_cast<double>(truth), static_cast<double>(r.rel_error)) << f << ", tol = " << tolerance;
            EXPECT_LE(static_cast<double>(r.rel_error), std::stod(tolerance)) << f << ", tol = " << tolerance;
        }
    }
}

TEST(SharedTailNest, CostsFewerEvaluationsThanTheAdaptiveNestAndAllocatesNothing) {
    const auto scene = cases().front().make<double>();
    const double tolerances_here[] = {1e-4, 1e-6, 1e-10, 1e-12};
    // The node tables of every tolerance band's orders are built once, at first use.
    for (double tol : tolerances_here) (void)crush_probability(scene, 50.0, options(tol));
    const double forces[] = {5.0, 30.0, 80.0, 300.0};
    std::size_t evaluations[4][4] = {};
    const long before = allocations.load();
    for (int t = 0; t < 4; ++t)
        for (int k = 0; k < 4; ++k)
            evaluations[t][k] = crush_probability(scene, forces[k], options(tolerances_here[t])).evaluations;
    EXPECT_EQ(allocations.load() - before, 0);
    // The adaptive nest spent 3300 evaluations per point at 1e-10. The shared
    // nodes take 1581 at 5, 30 and 80 N and 2139 at 300 N, where three size nodes
    // take the calibration's sums; evaluating those nodes again costs 1767 and 2418.
    for (int k = 0; k < 4; ++k) EXPECT_LT(evaluations[2][k], k < 3 ? 1700u : 2300u) << forces[k];
}
