// Catastrophic inputs (issue 7): parameters at the edges of double range,
// subnormal and huge mean forces, bounds that coincide. Each case must either
// compute P correctly (against the long double instantiation of the same scene)
// or throw crushprob::invalid_parameter with a message naming the parameter;
// anything else (NaN, a wrong number, another exception type) fails.
//
// And the closed-form paths against the generic quadrature path: the same
// model wrapped as a plain callable.

#include "stress_support.hpp"

#include <crushprob/force/callable.hpp>
#include <crushprob/size/sieve_table.hpp>
#include <crushprob/size/truncated_lognormal.hpp>
#include <crushprob/strength/callable.hpp>
#include <crushprob/strength/lognormal.hpp>
#include <crushprob/strength/uniform.hpp>

#include <boost/math/special_functions/gamma.hpp>

#include <cfloat>
#include <chrono>
#include <functional>
#include <typeinfo>

using namespace crushprob_stress;
using crushprob::probability_result;

namespace {

constexpr double dbl_max = std::numeric_limits<double>::max();
constexpr double dbl_min = std::numeric_limits<double>::min();
constexpr double dbl_denorm = std::numeric_limits<double>::denorm_min();

struct point_pair {
    double s, z;
};

template <class Real>
crushprob::power_law_strength<Real> eq3() {
    return {Real(0.0395), Real(-0.5), Real(160), Real(640)};
}
template <class Real>
crushprob::power_exponential_force<Real> eq1() {
    return {Real(2.6), Real(53), Real(15), Real(54)};
}
template <class Real>
crushprob::exponential_tail_force<Real> eq2() {
    return {Real(247), Real(3.77), Real(2)};
}
template <class Real>
crushprob::two_regime_force<Real> eq11() {
    return {Real(0.74), Real(0.40), Real(0.34), Real(20.3), Real(-4.67), Real(-41.6), Real(0.9)};
}

enum class outcome { computed, rejected };

/// Runs a scene built by `make(zero)` at `mean_force` in double and, when double
/// computes, in long double; checks the result or the rejection.
template <class Make>
outcome correct_or_rejected(const std::string& label, Make make, double mean_force) {
    SCOPED_TRACE(label);
    std::printf("[edge] %s ...\n", label.c_str());
    std::fflush(stdout);
    const auto start = std::chrono::steady_clock::now();
    probability_result<double> r;
    try {
        const auto sc = make(0.0);
        r = crushprob::crush_probability(sc, mean_force);
    } catch (const crushprob::invalid_parameter& e) {
        const std::string message = e.what();
        EXPECT_NE(message.find("parameter '"), std::string::npos) << "unclear rejection: " << message;
        // A rejection must name what the caller gave, not a helper it never called.
        for (const char* internal : {"log_upper_incomplete_gamma", "log_erfc", "log_diff_exp"})
            EXPECT_EQ(message.find(internal), std::string::npos) << "rejection names an internal function: " << message;
        std::printf("[edge] %-60s rejected: %s\n", label.c_str(), message.c_str());
        return outcome::rejected;
    } catch (const std::exception& e) {
        ADD_FAILURE() << label << " threw " << typeid(e).name() << " (not invalid_parameter): " << e.what();
        return outcome::rejected;
    }
    EXPECT_FALSE(std::isnan(r.value) || std::isnan(r.log_value) || std::isnan(r.rel_error))
        << "P = " << r.value << ", ln P = " << r.log_value;
    EXPECT_GE(r.value, 0.0);
    EXPECT_FALSE(r.log_value == std::numeric_limits<double>::infinity());
    const double double_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::printf("[edge]   double: P = %.17g, ln P = %.17g, rel_error %.3g, valid %d (%.3f s)\n", r.value, r.log_value,
                r.rel_error, int(r.valid), double_seconds);
    std::fflush(stdout);
    // The reference is the long double instantiation: its exponent range (to
    // 1e±4932) takes these scenes far from over- and underflow, which is what is
    // being tested, and it costs a fraction of the 50-digit type here, where
    // extreme arguments make the special functions slow. Its 64-bit significand
    // judges 1e-10 with room to spare.
    probability_result<long double> ref;
    try {
        crushprob::evaluation_options<long double> o;
        o.relative_tolerance = 1e-17L;
        ref = crushprob::crush_probability(make(0.0L), static_cast<long double>(mean_force), o);
    } catch (const std::exception& e) {
        ADD_FAILURE() << label << ": double computes P = " << r.value << " but long double throws: " << e.what();
        return outcome::computed;
    }
    double error = 0;
    const long double log_ref = ref.log_value;
    if (std::isnan(log_ref)) {
        ADD_FAILURE() << label << ": the long double reference is NaN";
    } else if (std::fabs(log_ref) > dbl_max) {
        // ln P itself is beyond double: −∞ (P = 0) is the correctly rounded answer.
        EXPECT_EQ(r.log_value, -std::numeric_limits<double>::infinity());
        EXPECT_EQ(r.value, 0.0);
    } else {
        const bool normal = log_ref > std::log(1e-300) && log_ref < std::log(dbl_max);
        error = normal ? static_cast<double>(std::fabs((r.value - ref.value) / ref.value))
                       : static_cast<double>(std::fabs((r.log_value - log_ref) / log_ref));
        EXPECT_LE(error, 1e-10) << "P = " << r.value << ", ln P = " << r.log_value
                                << ", long double ln P = " << static_cast<double>(log_ref);
    }
    std::printf("[edge] %-60s computed: ln P = %.17g (error %.3g)\n", label.c_str(), r.log_value, error);
    return outcome::computed;
}

template <class Force, class Strength>
auto plain(Force force, Strength strength) {
    return [=](auto zero) {
        return crushprob::make_scene(force(zero), strength(zero));
    };
}

}  // namespace

TEST(Edges, ForceParametersAtTheEdgesOfDoubleRange) {
    auto with_eq3 = [](auto force) { return plain(force, [](auto z) { return eq3<decltype(z)>(); }); };
    auto pe = [](double a, double b, double c, double d) {
        return [=](auto z) { using R = decltype(z); return crushprob::power_exponential_force<R>(R(a), R(b), R(c), R(d)); };
    };
    auto et = [](double alpha, double beta, double f_min) {
        return [=](auto z) { using R = decltype(z); return crushprob::exponential_tail_force<R>(R(alpha), R(beta), R(f_min)); };
    };
    correct_or_rejected("power_exponential a=b=0, c=1 (pure exponential)", with_eq3(pe(0, 0, 1, 0)), 50);
    correct_or_rejected("power_exponential c=1e-300", with_eq3(pe(2.6, 53, 1e-300, 54)), 50);
    correct_or_rejected("power_exponential c=1e300", with_eq3(pe(2.6, 53, 1e300, 54)), 50);
    correct_or_rejected("power_exponential a=1e300", with_eq3(pe(1e300, 53, 15, 54)), 50);
    correct_or_rejected("power_exponential d=1e300", with_eq3(pe(2.6, 53, 15, 1e300)), 50);
    correct_or_rejected("power_exponential d=-1e300", with_eq3(pe(2.6, 53, 15, -1e300)), 50);
    correct_or_rejected("power_exponential b=1e6", with_eq3(pe(2.6, 1e6, 15, 54)), 50);
    // Regression: log_survival formed ln(α/β), which over- or underflows here.
    auto with_weibull = [](auto force) {
        return plain(force, [](auto z) { using R = decltype(z); return crushprob::weibull_strength<R>(R(3), R(300)); });
    };
    correct_or_rejected("exponential_tail alpha=1e300, beta=1e-300 x weibull", with_weibull(et(1e300, 1e-300, 0)), 50);
    // With a Weibull only the weakest grains can crush here (H(xF̄) below double
    // range where g lives): the log-space strength integral (K4); a power law
    // n = −1.5 takes the plain generic path.
    correct_or_rejected("exponential_tail alpha=1e-300, beta=1e300 x weibull", with_weibull(et(1e-300, 1e300, 0)), 50);
    correct_or_rejected("exponential_tail alpha=1e-300, beta=1e300 x power_law n=-1.5",
                        plain(et(1e-300, 1e300, 0),
                              [](auto z) { using R = decltype(z); return crushprob::power_law_strength<R>(R(1), R(-1.5), R(160), R(640)); }),
                        50);
    correct_or_rejected("exponential_tail alpha=1e300, beta=1e-10 x weibull", with_weibull(et(1e300, 1e-10, 0)), 50);
    // Regression (K1): the Eq. 8 closed form took ln(kα/β) and ln(F̄/β) as
    // quotients, which over- or underflow: ln P = ±∞ for finite ln P.
    correct_or_rejected("Eq. 8: exponential_tail alpha=1e300, beta=1e-300 x Eq. 3", with_eq3(et(1e300, 1e-300, 0)), 50);
    correct_or_rejected("Eq. 8: exponential_tail alpha=1e-300, beta=1e300 x Eq. 3", with_eq3(et(1e-300, 1e300, 0)), 50);
    correct_or_rejected("Eq. 8: exponential_tail alpha=1e300, beta=1e-10 x Eq. 3", with_eq3(et(1e300, 1e-10, 0)), 50);
    correct_or_rejected("exponential_tail f_min=1e300", with_eq3(et(247, 3.77, 1e300)), 50);
    correct_or_rejected("exponential_tail alpha=dbl_min", with_eq3(et(dbl_min, 3.77, 2)), 50);
}

TEST(Edges, TwoRegimeParametersAtTheEdgesOfDoubleRange) {
    auto scene = [](double A1, double mu, double sigma, double A2, double B2, double theta, double u_break) {
        return [=](auto z) {
            using R = decltype(z);
            return crushprob::make_scene(crushprob::two_regime_force<R>(R(A1), R(mu), R(sigma), R(A2), R(B2), R(theta), R(u_break)),
                                         crushprob::characteristic_stress_strength<R>(R(40e6)),
                                         crushprob::uniform_radius<R>(R(1e-3), R(2e-3)));
        };
    };
    correct_or_rejected("two_regime sigma=1e-300", scene(0.74, 0.4, 1e-300, 20.3, -4.67, -41.6, 0.9), 60);
    correct_or_rejected("two_regime sigma=1e300", scene(0.74, 0.4, 1e300, 20.3, -4.67, -41.6, 0.9), 60);
    correct_or_rejected("two_regime A1=1e300", scene(1e300, 0.4, 0.34, 20.3, -4.67, -41.6, 0.9), 60);
    correct_or_rejected("two_regime B2=-1e-300", scene(0.74, 0.4, 0.34, 20.3, -1e-300, -41.6, 0.9), 60);
    correct_or_rejected("two_regime B2=-1e300", scene(0.74, 0.4, 0.34, 20.3, -1e300, -41.6, 0.9), 60);
    // Regression of the model: cos θ came from a rounded radian argument (error 7e-8
    // in P); and of the Eq. 15 fast path (K6), which had its own copy of Eq. 11
    // without that fix: it now evaluates the model's two_regime_terms.
    correct_or_rejected("two_regime theta_deg=89.9999999", scene(0.74, 0.4, 0.34, 20.3, -4.67, 89.9999999, 0.9), 60);
    correct_or_rejected("two_regime u_break=1e300 (Gaussian only)", scene(0.74, 0.4, 0.34, 20.3, -4.67, -41.6, 1e300), 60);
    correct_or_rejected("two_regime u_break=-1e300 (exponential only)", scene(0.74, 0.4, 0.34, 20.3, -4.67, -41.6, -1e300), 60);
    correct_or_rejected("two_regime A1=0", scene(0, 0.4, 0.34, 20.3, -4.67, -41.6, 0.9), 60);
    // Regression of the model: ln(A2/(−B2 cos θ)) overflowed for a tail this slow;
    // and of the fast path's copy of Eq. 11 (K6), which formed the quotient: P = 0
    // for ln P = 712.5.
    correct_or_rejected("two_regime B2=-1e-308", scene(0.74, 0.4, 0.34, 20.3, -1e-308, -41.6, 0.9), 1e-3);
    // Regression (K3): with A2 = 0 every grain's f lies in the empty exponential
    // regime, ln S = −∞ at both ends of the size integral, and the −∞ shift gave
    // NaN (boost::math::evaluation_error). P is exactly 0.
    correct_or_rejected("two_regime A2=0 (Eq. 15)", scene(0.74, 0.4, 0.34, 0, -4.67, -41.6, 0.9), 60);
    correct_or_rejected("two_regime mu=1e300", scene(0.74, 1e300, 0.34, 20.3, -4.67, -41.6, 0.9), 60);
}

TEST(Edges, StrengthParametersAtTheEdgesOfDoubleRange) {
    auto with_eq1 = [](auto strength) { return plain([](auto z) { return eq1<decltype(z)>(); }, strength); };
    auto pl = [](double k, double exponent, double lo, double hi) {
        return [=](auto z) { using R = decltype(z); return crushprob::power_law_strength<R>(R(k), R(exponent), R(lo), R(hi)); };
    };
    auto wb = [](double shape, double scale) {
        return [=](auto z) { using R = decltype(z); return crushprob::weibull_strength<R>(R(shape), R(scale)); };
    };
    auto un = [](double lo, double hi) {
        return [=](auto z) { using R = decltype(z); return crushprob::uniform_strength<R>(R(lo), R(hi)); };
    };
    auto ln = [](double mu, double s) {
        return [=](auto z) { using R = decltype(z); return crushprob::lognormal_strength<R>(R(mu), R(s)); };
    };
    correct_or_rejected("power_law k=1e-300 on [0, 1]", with_eq1(pl(1e-300, 0, 0, 1)), 50);
    correct_or_rejected("power_law exponent=300 on [1, 2]", with_eq1(pl(1e-88, 300, 1, 2)), 50);
    correct_or_rejected("power_law exponent=-3 on [1e-300, 1e300]", with_eq1(pl(1, -3, 1e-300, 1e300)), 50);
    correct_or_rejected("power_law exponent=-0.5 on [0, 1e300]", with_eq1(pl(1e-150, -0.5, 0, 1e300)), 50);
    correct_or_rejected("weibull shape=1e-300", with_eq1(wb(1e-300, 300)), 50);
    correct_or_rejected("weibull shape=1e300", with_eq1(wb(1e300, 300)), 50);
    correct_or_rejected("weibull scale=1e-300", with_eq1(wb(3, 1e-300)), 50);
    // Regression (K4): when the grains that can crush have H(Φ) below the smallest
    // double (here (Φ/λ)³ ≈ 1e-900), the integrand vanished at every node: P = 0
    // for ln P = −2061. The strength integral is then redone with ln H. Same for
    // the uniform case below (H ≈ 1e-306).
    correct_or_rejected("weibull scale=1e300", with_eq1(wb(3, 1e300)), 50);
    correct_or_rejected("uniform [0, 1e-300]", with_eq1(un(0, 1e-300)), 50);
    correct_or_rejected("uniform [0, dbl_max]", with_eq1(un(0, dbl_max)), 50);
    correct_or_rejected("uniform [1e300, 1.5e300]", with_eq1(un(1e300, 1.5e300)), 50);
    correct_or_rejected("lognormal log_sd=1e-300", with_eq1(ln(5.8, 1e-300)), 50);
    correct_or_rejected("lognormal log_sd=1e300", with_eq1(ln(5.8, 1e300)), 50);
    correct_or_rejected("lognormal log_mean=700", with_eq1(ln(700, 0.3)), 50);
    correct_or_rejected("lognormal log_mean=-700", with_eq1(ln(-700, 0.3)), 50);
}

TEST(Edges, SizeParametersAtTheEdgesOfDoubleRange) {
    auto scene = [](double sigma, double r_min, double r_max) {
        return [=](auto z) {
            using R = decltype(z);
            return crushprob::make_scene(eq11<R>(), crushprob::characteristic_stress_strength<R>(R(sigma)),
                                         crushprob::uniform_radius<R>(R(r_min), R(r_max)));
        };
    };
    correct_or_rejected("char_stress sigma=1e300", scene(1e300, 1e-3, 2e-3), 60);
    correct_or_rejected("char_stress sigma=1e-300", scene(1e-300, 1e-3, 2e-3), 60);
    correct_or_rejected("uniform_radius [1e-300, 2e-300]", scene(40e6, 1e-300, 2e-300), 60);
    correct_or_rejected("uniform_radius [1e150, 2e150] (strength overflows)", scene(40e6, 1e150, 2e150), 60);
}

TEST(Edges, SubnormalTinyAndHugeMeanForces) {
    const auto eq7 = plain([](auto z) { return eq1<decltype(z)>(); }, [](auto z) { return eq3<decltype(z)>(); });
    const auto eq8 = plain([](auto z) { return eq2<decltype(z)>(); }, [](auto z) { return eq3<decltype(z)>(); });
    const auto eq15 = [](auto z) {
        using R = decltype(z);
        return crushprob::make_scene(eq11<R>(), crushprob::characteristic_stress_strength<R>(R(40e6)),
                                     crushprob::uniform_radius<R>(R(1e-3), R(2e-3)));
    };
    // Strength down to 0 N: at tiny F̄ only the weakest grains can crush, P ≈ (F̄/λ)^m.
    const auto weibull_eq8 = plain([](auto z) { return eq2<decltype(z)>(); },
                                   [](auto z) { using R = decltype(z); return crushprob::weibull_strength<R>(R(0.5), R(300)); });
    const auto weibull_eq7 = plain([](auto z) { return eq1<decltype(z)>(); },
                                   [](auto z) { using R = decltype(z); return crushprob::weibull_strength<R>(R(3), R(300)); });
    for (double f : {dbl_denorm, 1e-310, dbl_min, 1e-300, 1e-30, 1e30, dbl_max}) {
        const std::string at = " at F = " + crushprob::detail::format_value(f);
        // Regression: log_survival(∞) of the power-exponential was ∞ − ∞ and an
        // invalid_parameter naming log_upper_incomplete_gamma_ratio's 'z'.
        correct_or_rejected("Eq. 7" + at, eq7, f);
        correct_or_rejected("Eq. 8" + at, eq8, f);
        // Regressions (K3, K4): at F̄ ≤ DBL_MIN every Φ/F̄ of Eq. 15 is ∞ and the −∞
        // shift gave NaN; strengths from 0 N put all of P where H(xF̄) is tiny,
        // below double range (Weibull(3) from 1e-300 N) or formed from a subnormal
        // product x F̄ (F̄ = 4.9e-324), which the log-space strength integral takes
        // apart as ln x + ln F̄.
        correct_or_rejected("Eq. 15" + at, eq15, f);
        correct_or_rejected("exp tail x weibull(0.5, 300)" + at, weibull_eq8, f);
        correct_or_rejected("Eq. 1 x weibull(3, 300)" + at, weibull_eq7, f);
    }
}

TEST(Edges, CoincidingBoundsAreRejectedNamingTheUpperBound) {
    using crushprob_test::throws_naming;
    EXPECT_TRUE(throws_naming<crushprob::invalid_parameter>([] { crushprob::power_law_strength<double>(1, -0.5, 160, 160); },
                                                            {"power_law_strength", "'max'", "160"}));
    EXPECT_TRUE(throws_naming<crushprob::invalid_parameter>([] { crushprob::uniform_strength<double>(160, 160); },
                                                            {"uniform_strength", "'max'"}));
    EXPECT_TRUE(throws_naming<crushprob::invalid_parameter>([] { crushprob::uniform_radius<double>(1e-3, 1e-3); },
                                                            {"uniform_radius", "'r_max'"}));
    EXPECT_TRUE(throws_naming<crushprob::invalid_parameter>(
        [] { crushprob::truncated_lognormal_radius<double>(-6.5, 0.3, 1e-3, 1e-3); }, {"truncated_lognormal", "'r_max'"}));
    EXPECT_TRUE(throws_naming<crushprob::invalid_parameter>(
        [] { crushprob::sieve_table_size<double>({1e-3, 1e-3}, {0, 100}, crushprob::size_basis::number); },
        {"sieve_table_size", "'diameters_m[1]'"}));
    EXPECT_TRUE(throws_naming<crushprob::invalid_parameter>(
        [] {
            crushprob::make_callable_strength<double>([](double) { return 1.0; }, [](double p) { return p - 1; }, 1.0, 1.0);
        },
        {"callable_strength", "'upper'"}));
}

TEST(Edges, BoundsOneUlpApartComputeTheLimit) {
    // The strength range is a single grain class: P → mass · S(Φ/F̄).
    const double lo = 160, hi = std::nextafter(160.0, 1e9);
    for (double f : {10.0, 80.0, 1000.0}) {
        // Regression (K2): the Eq. 8 closed form took the difference Γ(s, t_lo) −
        // Γ(s, t_hi) of two values one ulp apart: ln P off by 0.34 at 10 N, P = 0 at
        // 80 N (true ln P = −40.3). Close bounds now integrate over the exact width.
        correct_or_rejected("Eq. 8 with power_law on [160, 160+ulp] at F = " + std::to_string(f),
                            plain([](auto z) { return eq2<decltype(z)>(); },
                                  [=](auto z) { using R = decltype(z); return crushprob::power_law_strength<R>(R(0.0395), R(-0.5), R(lo), R(hi)); }),
                            f);
        {
            // And against the limit itself, independent of the closed form's
            // algorithm (which the long double reference shares): mass · S(Φ_lo/F̄),
            // exact to the integrand's variation over one ulp, β·ulp/F̄ ~ 1e-14.
            const crushprob::power_law_strength<long double> narrow(0.0395L, -0.5L, lo, hi);
            const long double limit = narrow.mass() * eq2<long double>().survival(static_cast<long double>(lo) / f);
            const double p = crushprob::crush_probability(
                                 crushprob::make_scene(eq2<double>(), crushprob::power_law_strength<double>(0.0395, -0.5, lo, hi)), f)
                                 .value;
            EXPECT_LE(std::fabs(static_cast<double>((p - limit) / limit)), 1e-10) << "F = " << f << ": P = " << p;
        }
        correct_or_rejected("Eq. 2 with power_law exponent -1.5 (generic path) on [160, 160+ulp] at F = " + std::to_string(f),
                            plain([](auto z) { return eq2<decltype(z)>(); },
                                  [=](auto z) { using R = decltype(z); return crushprob::power_law_strength<R>(R(0.0395), R(-1.5), R(lo), R(hi)); }),
                            f);
        correct_or_rejected("Eq. 1 with uniform on [160, 160+ulp] at F = " + std::to_string(f),
                            plain([](auto z) { return eq1<decltype(z)>(); },
                                  [=](auto z) { using R = decltype(z); return crushprob::uniform_strength<R>(R(lo), R(hi)); }),
                            f);
        correct_or_rejected("Eq. 15 with radii [1e-3, 1e-3+ulp] at F = " + std::to_string(f),
                            [=](auto z) {
                                using R = decltype(z);
                                return crushprob::make_scene(eq11<R>(), crushprob::characteristic_stress_strength<R>(R(40e6)),
                                                             crushprob::uniform_radius<R>(R(1e-3), R(std::nextafter(1e-3, 1.0))));
                            },
                            f);
    }
}

// --- Closed forms against the generic path ---------------------------------

namespace {

/// Evaluates both scenes at each requested tolerance and expects agreement to
/// that tolerance. Returns the largest |ΔP|/P relative to the tolerance.
template <class Closed, class Generic>
double agree(const std::string& label, const Closed& closed, const Generic& generic, double mean_force) {
    double worst = 0;
    for (double tol : {1e-6, 1e-9, 1e-12}) {
        crushprob::evaluation_options<double> o;
        o.relative_tolerance = tol;
        probability_result<double> a, b;
        try {
            a = crushprob::crush_probability(closed, mean_force, o);
            b = crushprob::crush_probability(generic, mean_force, o);
        } catch (const std::exception& e) {
            ADD_FAILURE() << label << " at F = " << mean_force << ", tolerance " << tol << " threw: " << e.what();
            return std::numeric_limits<double>::infinity();
        }
        const double difference = std::abs(a.value - b.value) / a.value;
        EXPECT_LE(difference, tol) << label << " at F = " << mean_force << ", tolerance " << tol << ": closed " << a.value
                                   << ", generic " << b.value;
        worst = std::max(worst, difference / tol);
    }
    return worst;
}

/// Mean forces where P lies in [1e-200, 1): the callable survival is an exp–sinh
/// quadrature of the pdf, which underflows where the closed form does not.
std::vector<double> moderate_forces(rng& g, double weakest) {
    return {weakest / g.log_uniform(1, 30), weakest / g.log_uniform(1, 30)};
}

}  // namespace

TEST(ClosedForms, Eq8AgreesWithTheExponentialTailAsACallable) {
    rng g(77);
    double worst = 0;
    int cases = 0;
    for (int n = 0; n < 25; ++n) {
        const auto force = draw_exponential_tail(g);
        power_law_params strength = draw_power_law(g);
        strength.exponent = g.uniform(-0.99, 2);  // the closed form needs exponent > −1
        const auto tail = make<double>(force);
        const auto law = make<double>(strength);
        const auto closed = crushprob::make_scene(tail, law);
        const auto generic = crushprob::make_scene(
            crushprob::make_callable_force<double>([=](double f) { return force.alpha * std::exp(-force.beta * f); },
                                                   force.f_min),
            law);
        for (double f : moderate_forces(g, strength.min)) {
            worst = std::max(worst, agree(describe(force) + " " + describe(strength), closed, generic, f));
            ++cases;
        }
    }
    std::printf("[closed] Eq. 8 vs callable exponential tail: %d cases, worst |dP|/P = %.3g x tolerance\n", cases, worst);
}

TEST(ClosedForms, PowerExponentialSurvivalAgreesWithItsPdfAsACallable) {
    rng g(78);
    double worst = 0;
    int cases = 0;
    for (int n = 0; n < 25; ++n) {
        // A pdf of f = F/F̄ has mean 1: draw the shape so that its mean is of that
        // order ((b+1)/c − a ∈ [0.5, 2]). The callable's exp–sinh survival places
        // its nodes on the scale of one and misses a peak hundreds of units out,
        // which the sweep's ranges (b = 2000, c = 0.1: mean 2e4) produce.
        power_exponential_params force{};
        force.a = g.uniform(0, 10);
        force.c = g.log_uniform(0.1, 100);
        force.b = std::max(0.0, force.c * (force.a + g.uniform(0.5, 2)) - 1);
        force.d = static_cast<double>(
            crushprob::power_exponential_force<reference_real>(force.a, force.b, force.c, 0).log_survival(reference_real(0)));
        const auto strength = draw_power_law(g);
        const auto model = make<double>(force);
        const auto closed = crushprob::make_scene(model, make<double>(strength));
        const auto generic = crushprob::make_scene(
            crushprob::make_callable_force<double>([model](double f) { return model.pdf(f); }), make<double>(strength));
        for (double f : moderate_forces(g, strength.min)) {
            worst = std::max(worst, agree(describe(force) + " " + describe(strength), closed, generic, f));
            ++cases;
        }
    }
    std::printf("[closed] power-exponential survival vs callable pdf: %d cases, worst |dP|/P = %.3g x tolerance\n", cases,
                worst);
}

TEST(ClosedForms, StrengthModelsAgreeWithThemselvesAsCallables) {
    rng g(79);
    double worst = 0;
    int cases = 0;
    for (int n = 0; n < 25; ++n) {
        const auto force = make<double>(draw_power_exponential(g));
        const auto law_params = draw_power_law(g);
        const auto law = make<double>(law_params);
        const auto law_callable = crushprob::make_callable_strength<double>(
            [law](double p) { return law.pdf(p); }, [law](double p) { return law.cdf(p); },
            [law](double p) { return law.survival(p); }, law.lower(), law.upper());
        for (double f : moderate_forces(g, law_params.min)) {
            worst = std::max(worst, agree(describe(law_params), crushprob::make_scene(force, law),
                                          crushprob::make_scene(force, law_callable), f));
            ++cases;
        }
        const auto weibull_params = draw_weibull(g);
        const auto weibull = make<double>(weibull_params);
        const auto weibull_callable = crushprob::make_callable_strength<double>(
            [weibull](double p) { return weibull.pdf(p); }, [weibull](double p) { return weibull.cdf(p); },
            [weibull](double p) { return weibull.survival(p); }, 0.0, std::numeric_limits<double>::infinity());
        for (double f : moderate_forces(g, weibull_params.scale)) {
            worst = std::max(worst, agree(describe(weibull_params), crushprob::make_scene(force, weibull),
                                          crushprob::make_scene(force, weibull_callable), f));
            ++cases;
        }
    }
    std::printf("[closed] power-law and Weibull strengths vs callables: %d cases, worst |dP|/P = %.3g x tolerance\n", cases,
                worst);
}

// --- Regressions for the bugs these suites found ----------------------------

TEST(Regressions, CallableStrengthQuantileFindsARootThatUnderflows) {
    // Weibull(0.5, 300) has Φ(p) = 300 p² ≈ 3e-398 at p = 1e-200: no relative
    // tolerance can be met, and quantile threw computation_error, which made
    // every P of such a callable strength throw (tanh–sinh samples u that small).
    const crushprob::weibull_strength<double> w(0.5, 300);
    const auto callable = crushprob::make_callable_strength<double>(
        [w](double p) { return w.pdf(p); }, [w](double p) { return w.cdf(p); }, [w](double p) { return w.survival(p); },
        0.0, std::numeric_limits<double>::infinity());
    for (double p : {1e-200, 1e-300}) {
        double phi = -1;
        EXPECT_NO_THROW(phi = callable.quantile(p)) << p;
        EXPECT_GE(phi, 0.0);
        EXPECT_LE(phi, 2 * dbl_min) << p;
    }
    EXPECT_NEAR(callable.quantile(1e-10) / w.quantile(1e-10), 1.0, 1e-12);
    // A root decades below the first bracket [0, 1]: Φ ≈ 8e-78 N for Weibull(3.48, 84)
    // at p = 6e-276 (a tanh–sinh node); TOMS 748 ran out of its 500 iterations.
    const crushprob::weibull_strength<double> w2(3.4828395777524301, 84.412776554692499);
    const auto callable2 = crushprob::make_callable_strength<double>(
        [w2](double p) { return w2.pdf(p); }, [w2](double p) { return w2.cdf(p); }, [w2](double p) { return w2.survival(p); },
        0.0, std::numeric_limits<double>::infinity());
    for (double p : {6.1282690682924326e-276, 1e-200, 1e-10, 0.3}) {
        double phi = -1;
        EXPECT_NO_THROW(phi = callable2.quantile(p)) << p;
        EXPECT_NEAR(phi / w2.quantile(p), 1.0, 1e-12) << p;
    }
}

TEST(Regressions, ForceSurvivalsStayFiniteInLogSpace) {
    // ln S of the exponential tail formed ln(α/β), ±∞ when the quotient leaves double.
    const crushprob::exponential_tail_force<double> wide(1e300, 1e-300, 0);
    EXPECT_DOUBLE_EQ(wide.log_survival(1.0), std::log(1e300) - std::log(1e-300) - 1e-300);
    const crushprob::exponential_tail_force<double> narrow(1e-300, 1e300, 0);
    EXPECT_DOUBLE_EQ(narrow.log_survival(0.0), std::log(1e-300) - std::log(1e300));
    // The power-exponential at f = ∞ (Φ over a subnormal F̄) was ∞ − ∞, and its
    // survival threw naming an internal function's 'z'.
    const auto eq1_force = eq1<double>();
    EXPECT_EQ(eq1_force.log_pdf(std::numeric_limits<double>::infinity()), -std::numeric_limits<double>::infinity());
    EXPECT_EQ(eq1_force.log_survival(std::numeric_limits<double>::infinity()), -std::numeric_limits<double>::infinity());
    EXPECT_EQ(eq1_force.log_survival(1e308), -std::numeric_limits<double>::infinity());
    // Two-regime: cos θ near 90° to full relative accuracy; a slowly decaying tail
    // whose factor A2/(−B2 cos θ) overflows.
    const crushprob::two_regime_force<double> steep(0.74, 0.4, 0.34, 20.3, -4.67, 89.9999999, 0.9);
    // The long double twin from the same doubles: 89.9999999L is a different angle.
    const crushprob::two_regime_force<long double> steep_ld(0.74, 0.4, 0.34, 20.3, -4.67, 89.9999999, 0.9);
    EXPECT_NEAR(steep.log_survival(1e-9, 0.5), static_cast<double>(steep_ld.log_survival(1e-9L, 0.5L)), 1e-13);
    const crushprob::two_regime_force<double> slow(0.74, 0.4, 0.34, 20.3, -1e-308, -41.6, 0.9);
    EXPECT_TRUE(std::isfinite(slow.log_survival(2.0, 0.5)));
    EXPECT_NEAR(slow.log_survival(2.0, 0.5), std::log(20.3) + 308 * std::log(10.0) - std::log(std::cos(41.6 * boost::math::constants::pi<double>() / 180)), 1e-9);
}

TEST(Regressions, IncompleteGammaRatioConvergesAtTheTopOfDoubleRange) {
    // Found by fuzz_scene_file: Eq. 1 with c·a = 1.797e308 threw "continued
    // fraction ... did not converge for s = 1": past z ≈ 1e292 the fraction's
    // reciprocal 1/b is subnormal and its ratios never came within ε of 1. The
    // reference is the same function in 50 digits, whose exponent range keeps
    // these z ordinary numbers.
    const double top = 1.79736913486231573e308;
    for (const point_pair p : {point_pair{1, top}, point_pair{2.5, 1e308}, point_pair{1, 2e292}, point_pair{54, dbl_max},
                               point_pair{1e300, 1.7e308}, point_pair{1e307, 1.7e308}, point_pair{0.5, 1e300},
                               point_pair{3, 1e250}}) {
        const double value = crushprob::log_upper_incomplete_gamma_ratio(p.s, p.z);
        const reference_real reference =
            crushprob::log_upper_incomplete_gamma_ratio(reference_real(p.s), reference_real(p.z));
        // The ratio is a number near 1; its log is computed to a few ε absolutely.
        EXPECT_LE(std::abs(value - static_cast<double>(reference)), 4 * DBL_EPSILON * (1 + std::abs(value)))
            << "s = " << p.s << ", z = " << p.z << ": " << value << " against " << static_cast<double>(reference);
        const double log_gamma = crushprob::log_upper_incomplete_gamma(p.s, p.z);
        const reference_real log_gamma_reference = crushprob::log_upper_incomplete_gamma(reference_real(p.s), reference_real(p.z));
        // ln Γ(1e307, 1.7e308) ≈ 6.9e309 is itself beyond double.
        if (std::isinf(static_cast<double>(log_gamma_reference)))
            EXPECT_EQ(log_gamma, static_cast<double>(log_gamma_reference)) << "s = " << p.s << ", z = " << p.z;
        else
            EXPECT_LE(std::abs(log_gamma / static_cast<double>(log_gamma_reference) - 1), 4 * DBL_EPSILON)
                << "s = " << p.s << ", z = " << p.z;
    }
    // s = 1: Γ(1, z) = e^{-z} exactly, a ratio of 1.
    EXPECT_EQ(crushprob::log_upper_incomplete_gamma_ratio(1.0, top), 0.0);
}

TEST(Regressions, IncompleteGammaOfALargeOrderAtATinyArgumentDoesNotThrow) {
    // Found by fuzz_scene_file: Eq. 1 with a = 4.61e-300, b = 9995 (z = ca =
    // 1.6e-298); Boost.Math's gamma_p_derivative threw overflow_error from a
    // tgamma on the way to a density that underflows. Boost's functions are now
    // called with overflow to ∞ and underflow to 0.
    for (const point_pair p : {point_pair{9996, 1.6135e-298}, point_pair{9996, 1e-300}, point_pair{200, 1e-300},
                               point_pair{1e5, 1e-10}}) {
        const double value = crushprob::log_upper_incomplete_gamma_ratio(p.s, p.z);
        const reference_real reference =
            crushprob::log_upper_incomplete_gamma_ratio(reference_real(p.s), reference_real(p.z));
        EXPECT_LE(std::abs(value / static_cast<double>(reference) - 1), 64 * DBL_EPSILON) << "s = " << p.s << ", z = " << p.z;
    }
    const crushprob::power_exponential_force<double> force(4.61e-300, 9995, 35, 54);
    const crushprob::power_exponential_force<long double> force_ld(4.61e-300L, 9995, 35, 54);
    // ln S(0) = b ln a − d − ln c + ln ratio cancels terms of 6.9e6 down to 4.6e4:
    // a few ε of the terms, absolutely.
    EXPECT_LE(std::abs(force.log_survival(0.0) - static_cast<double>(force_ld.log_survival(0.0L))),
              8 * DBL_EPSILON * 9995 * std::abs(std::log(4.61e-300)));
    EXPECT_NEAR(force.normalised().log_survival(0.0), 0.0, 1e-9);
}

TEST(Regressions, NormalisingAMassBeyondThePrecisionIsRejectedNamingD) {
    // The same fuzzed scene: ln(mass) = 1e308 cancels d = −1e308 and leaves
    // nothing of ln c, so the "normalised" copy had mass e^{−19}.
    const crushprob::power_exponential_force<double> extreme(1e300, 0, 1.79736913486231573e08, -1e308);
    EXPECT_TRUE(crushprob_test::throws_naming<crushprob::invalid_parameter>([&] { (void)extreme.normalised(); },
                                                                            {"power_exponential_force", "'d'", "-1e+308"}));
    // Where the cancellation is ordinary the copy has mass one to a few ε.
    const crushprob::power_exponential_force<double> large_d(2.6, 53, 15, -1e4);
    EXPECT_NEAR(large_d.normalised().log_survival(0.0), 0.0, 1e-11);
}

namespace {

struct fuzzed_two_regime_lognormal {
    double sigma, a2, b2, theta_deg, log_mean;
};

/// Eq. 11 normalised (A1 = 0.74, μ = 0.4, u* = 0.9) with lognormal(log_mean, 0.3)
/// strengths and radii uniform on 1–2 mm, the family the fuzzer found slow: at
/// each F̄ and tolerance the error against long double is within the estimate
/// (or the tolerance), and the cost stays far from the nest's last panel.
void expect_honest_and_bounded(const fuzzed_two_regime_lognormal& p, std::initializer_list<double> mean_forces,
                               double largest_error) {
    const crushprob::two_regime_force<double> force(0.74, 0.40, p.sigma, p.a2, p.b2, p.theta_deg, 0.9);
    const crushprob::two_regime_force<long double> force_ld(0.74L, 0.40L, p.sigma, p.a2, p.b2, p.theta_deg, 0.9L);
    const auto scene = crushprob::make_scene(force.normalised(), crushprob::lognormal_strength<double>(p.log_mean, 0.3),
                                             crushprob::uniform_radius<double>(1e-3, 2e-3));
    const auto scene_ld =
        crushprob::make_scene(force_ld.normalised(), crushprob::lognormal_strength<long double>(p.log_mean, 0.3L),
                              crushprob::uniform_radius<long double>(1e-3L, 2e-3L));
    for (const double mean_force : mean_forces) {
        crushprob::evaluation_options<long double> reference_options;
        reference_options.relative_tolerance = 1e-16L;
        const auto reference = crushprob::crush_probability(scene_ld, static_cast<long double>(mean_force), reference_options);
        for (const double tolerance : {1e-6, 1e-10, 1e-12}) {
            crushprob::evaluation_options<double> o;
            o.relative_tolerance = tolerance;
            const auto r = crushprob::crush_probability(scene, mean_force, o);
            const double error = std::abs(static_cast<double>(static_cast<long double>(r.log_value) - reference.log_value));
            const std::string at = "theta " + std::to_string(p.theta_deg) + ", log_mean " + std::to_string(p.log_mean) +
                                   ", F " + std::to_string(mean_force) + ", tol " + std::to_string(tolerance);
            EXPECT_LE(error, std::max(tolerance, r.rel_error)) << at << ": estimate " << r.rel_error;
            EXPECT_LE(error, largest_error) << at;
            EXPECT_LT(r.evaluations, 200000u) << at;
        }
    }
}

}  // namespace

TEST(Regressions, LognormalStrengthWherePUnderflowsKeepsItsLowerTail) {
    // Found by fuzz_scene_probability as a 16-s input: Eq. 11 normalised with a
    // lognormal strength at F̄ = 1e-3 N. P ≈ e^{-811} is summed in log space,
    // where ln H was ln of the cdf, which is subnormal or zero over much of the
    // peak: P was off by 2.9e-6 with an estimate of 2.2e-8, and the size
    // integral, fed that noise, refined to its last panel (15.8 million
    // evaluations, 9 s). The reference is the long double instantiation, whose
    // cdf stays normal there.
    for (const double theta : {-41.6, -40.6})
        expect_honest_and_bounded({0.34, 20.3, -4.67, theta, 7.8}, {1e-3, 3e-4, 1e-6}, 1e-9);
}

TEST(Regressions, StrengthIntegralsNearSubnormalPTakeTheLogSpacePass) {
    // Found by fuzz_scene_probability (3.8 s): P ≈ 1e-314. The plain strength
    // integral's sum, subnormal, was kept over the log-space one wherever it was
    // larger by any amount, with an estimate of 0 from its few bits left; the
    // size integral fed that noise took 8.5 million evaluations.
    expect_honest_and_bounded({0.30, 22.3, -4.67, -14.6, 6.8}, {1e-3, 2e-3}, 1e-9);
}

TEST(Regressions, NoBisectionBelowTheRounding) {
    // Found by fuzz_scene_probability as a timeout (26 s a point): ln P ≈ −2.6e5,
    // where ε|ln P| alone is 6e-11, so at 1e-12 every strength integral and
    // the size integral bisected to their last panels (15 million evaluations).
    expect_honest_and_bounded({5.34, 22.3, -4.54, -41.6, 228}, {1e-3, 60}, 1e-8);
}
