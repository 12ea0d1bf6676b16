#ifndef CRUSHPROB_CORE_SPECIAL_FUNCTIONS_HPP
#define CRUSHPROB_CORE_SPECIAL_FUNCTIONS_HPP

/// \file
/// Special functions in log space: the upper incomplete gamma function, erfc
/// and differences of erfc, accurate where the values underflow the real type.

#include <crushprob/core/erfcx.hpp>
#include <crushprob/core/error.hpp>
#include <crushprob/core/working_precision.hpp>

#include <boost/math/constants/constants.hpp>
#include <boost/math/policies/policy.hpp>
#include <boost/math/quadrature/gauss.hpp>
#include <boost/math/special_functions/erf.hpp>
#include <boost/math/special_functions/gamma.hpp>
#include <boost/math/special_functions/expm1.hpp>
#include <boost/math/special_functions/log1p.hpp>
#include <boost/math/tools/precision.hpp>

#include <cmath>
#include <limits>
#include <type_traits>

namespace crushprob {

namespace detail {

/// Boost.Math's policy for the incomplete gamma functions here: overflow gives
/// ∞ and underflow 0, instead of Boost's overflow_error, which it raised from
/// inside gamma_p_derivative(9996, 1.6e-298) (a tgamma it takes on the way to a
/// density that underflows) and lgamma past 2.56e305. The callers take logs,
/// compare with safe_log_threshold and fall back on forms that hold there.
using overflow_to_infinity_policy =
    boost::math::policies::policy<boost::math::policies::overflow_error<boost::math::policies::ignore_error>,
                                  boost::math::policies::underflow_error<boost::math::policies::ignore_error>>;

}  // namespace detail

/// ln(e^a + e^b) without overflow or underflow.
template <class Real>
Real log_sum_exp(const Real& a, const Real& b) {
    using std::exp;
    using std::log;
    if (a == -std::numeric_limits<Real>::infinity()) return b;
    if (b == -std::numeric_limits<Real>::infinity()) return a;
    const Real hi = a > b ? a : b;
    const Real lo = a > b ? b : a;
    return hi + boost::math::log1p(exp(lo - hi));
}

/// ln(e^a − e^b) for a ≥ b; −∞ when a == b.
template <class Real>
Real log_diff_exp(const Real& a, const Real& b) {
    using std::exp;
    using std::log;
    if (b == -std::numeric_limits<Real>::infinity()) return a;
    const Real d = b - a;  // ≤ 0
    // log(-expm1(d)) loses nothing when d is near 0; log1p(-exp(d)) when d is very negative.
    if (d > -boost::math::constants::ln_two<Real>())
        return a + log(-boost::math::expm1(d));
    return a + boost::math::log1p(-exp(d));
}

namespace detail {

/// erfc in the fastest accurate form for the type: for double, through the
/// table erfcx of core/erfcx.hpp (one exponential where the C library's takes
/// two); the C library's for long double (a few ulps, a fraction of Boost's
/// cost); Boost's otherwise.
inline double fast_erfc(double x) { return erfc_by_erfcx(x); }
inline long double fast_erfc(long double x) { return std::erfc(x); }
template <class Real>
Real fast_erfc(const Real& x) {
    return boost::math::erfc(x);
}

/// a² − `square`, `square` being a² rounded, exactly for long double (by a fused
/// multiply–add) and 0 for other types. Where a = √y is rounded in the precision
/// y is held in, the rounding of a², ε a², would otherwise come back as ε a²
/// relative in erfc(√y) e^y through the root's correction (580ε at √y = 24).
/// double needs no such step: its working precision holds a² exactly
/// (square_root_gap).
template <class W>
W square_rounding(const W& a, const W& square) {
    if constexpr (std::is_same_v<W, long double>)
        return std::fma(a, a, -square);
    else
        return W(0);
}

/// e^y erfc(√y) for y ≥ 0, accurate where erfc(√y) underflows. Below √y = 26, the
/// product of erfc and exp at one argument a, √y rounded to Real, with a² formed
/// in the working precision (exactly, for long double) and split into its rounding to Real and the rest
/// (taken by one Taylor term of the exponential), and the root's own rounding
/// r = (y − a²)/(2a) taken back by the Taylor term (ln erfcx)'(a) r =
/// (2a − 2/(√π erfcx(a))) r. Above it the asymptotic series
/// (1/(a√π)) Σ (−1)^k (2k−1)!!/(2a²)^k (erfcx_asymptotic_sum). Only a², y − a² and
/// the series touch the working precision: long double's x87 arithmetic is slow.
/// For double, erfcx(a) of core/erfcx.hpp itself, with the same correction for
/// the rounding of the root and a² split exactly; y may be a double itself there
/// (Eq. 15's pieces at loose tolerances), which keeps x87 arithmetic out.
template <class Real, class Y = working_precision_t<Real>>
Real scaled_erfc_of_root(const Y& y) {
    using W = working_precision_t<Real>;
    using std::exp;
    using std::sqrt;
    const Real inverse_root_pi = 1 / boost::math::constants::root_pi<Real>();
    const Real a = sqrt(static_cast<Real>(y));
    if (!(a > 0)) return Real(1);
    if constexpr (std::is_same_v<Real, double>) {
        const double root_rest = square_root_gap(y, a) / (2 * a);
        const double value = erfcx_nonnegative(a);
        return value * (1 + root_rest * (2 * a - 2 * inverse_root_pi / value));
    }
    if (a >= 26) return static_cast<Real>(erfcx_asymptotic_sum(y) / sqrt(y)) * inverse_root_pi;
    const W square = W(a) * W(a);
    const W square_error = square_rounding(W(a), square);
    const Real square_rounded = static_cast<Real>(square);
    const Real square_rest = static_cast<Real>((square - W(square_rounded)) + square_error);
    const Real root_rest = static_cast<Real>((y - square) - square_error) / (2 * a);
    const Real value = exp(square_rounded) * fast_erfc(a) * (1 + square_rest);
    return value * (1 + root_rest * (2 * a - 2 * inverse_root_pi / value));
}

/// y^n for an integer n ≥ 1 by repeated squaring: about 2 log2 n multiplications,
/// with a relative rounding error under (n − 1)ε. The caller keeps y^n in range.
template <class Real>
Real integer_power(const Real& y, int n) {
    Real result = 1, square = y;
    for (;;) {
        if (n & 1) result *= square;
        n >>= 1;
        if (n == 0) return result;
        square *= square;
    }
}

/// Values at or above this are normal numbers whose logarithm loses nothing.
template <class Real>
Real safe_log_threshold() {
    return boost::math::tools::min_value<Real>() / boost::math::tools::epsilon<Real>();
}

/// ln(Γ(s, z) e^z z^{1-s}), the ratio of log_upper_incomplete_gamma_ratio, by
/// the continued fraction of Γ(s, z) e^z z^{-s} (modified Lentz) times z. The
/// product is formed before the log, which is then that of a number near 1: the
/// log of the fraction alone is near −ln z and adding ln z back would cost
/// |ln z| ε absolutely. Converges quickly for z > s + 1, which holds wherever
/// Γ(s, z) underflows.
template <class Real>
Real log_upper_gamma_ratio_continued_fraction(const Real& s, const Real& z) {
    using std::abs;
    using std::frexp;
    using std::ldexp;
    using std::log;
    const Real eps = boost::math::tools::epsilon<Real>();
    const Real tiny = boost::math::tools::min_value<Real>() / eps;
    // Past 1/tiny the reciprocal 1/b would be subnormal: the ratios d·c then
    // never come within ε of 1 and the fraction "does not converge" (z = 1.8e308
    // from a fuzzed scene). The equivalence transformation b_i → b_i/λ,
    // a_i → a_i/λ² keeps every term in range and multiplies the value by λ; a
    // power of two near √z makes the scaling exact.
    Real scale = 1;
    if (z > 1 / tiny) {
        int exponent = 0;
        (void)frexp(z, &exponent);
        scale = ldexp(Real(1), exponent / 2);
    }
    Real b = (z + 1 - s) / scale;
    const Real step = 2 / scale;
    Real c = 1 / tiny;
    Real d = 1 / b;
    Real h = d;
    for (int i = 1; i < 100000; ++i) {
        const Real an = -(Real(i) / scale) * ((Real(i) - s) / scale);
        b += step;
        d = an * d + b;
        if (abs(d) < tiny) d = tiny;
        c = b + an / c;
        if (abs(c) < tiny) c = tiny;
        d = 1 / d;
        const Real delta = d * c;
        h *= delta;
        if (abs(delta - 1) <= eps) return log(h * (z / scale));
    }
    throw computation_error("crushprob: continued fraction of the incomplete gamma function "
                            "did not converge for s = " +
                            format_value(s) + ", z = " + format_value(z));
}

}  // namespace detail

/// ln Γ(s, z), the logarithm of the upper incomplete gamma function, for s > 0, z ≥ 0.
/// Exact where Γ(s, z) itself underflows (z ≫ s).
template <class Real>
Real log_upper_incomplete_gamma(const Real& s, const Real& z) {
    using std::log;
    detail::require_positive("log_upper_incomplete_gamma", "s", s);
    if (!(z >= 0) || !(boost::math::isfinite)(z)) {
        if (z == std::numeric_limits<Real>::infinity()) return -std::numeric_limits<Real>::infinity();
        detail::throw_invalid("log_upper_incomplete_gamma", "z", "must be non-negative",
                              detail::format_value(z));
    }
    if (z > s + 1) {
        const Real q = boost::math::gamma_q(s, z, detail::overflow_to_infinity_policy());
        if (q >= detail::safe_log_threshold<Real>())
            return log(q) + boost::math::lgamma(s, detail::overflow_to_infinity_policy());
        return -z + (s - 1) * log(z) + detail::log_upper_gamma_ratio_continued_fraction(s, z);
    }
    return log(boost::math::gamma_q(s, z, detail::overflow_to_infinity_policy())) +
           boost::math::lgamma(s, detail::overflow_to_infinity_policy());
}

/// ln(Γ(s, z) / (e^{-z} z^{s-1})) for s > 0, z > 0: the upper incomplete gamma
/// relative to its integrand at z. Computed as Q(s, z)/P'(s, z) (regularised
/// forms whose ratio Boost.Math evaluates without the cancellation of ln Γ(s)
/// against s ln z − z), or by the continued fraction where they underflow.
template <class Real>
Real log_upper_incomplete_gamma_ratio(const Real& s, const Real& z) {
    using std::log;
    detail::require_positive("log_upper_incomplete_gamma_ratio", "s", s);
    detail::require_positive("log_upper_incomplete_gamma_ratio", "z", z);
    const Real threshold = detail::safe_log_threshold<Real>();
    const Real q = boost::math::gamma_q(s, z, detail::overflow_to_infinity_policy());
    const Real density = boost::math::gamma_p_derivative(s, z, detail::overflow_to_infinity_policy());
    if (q >= threshold && density >= threshold) return log(q) - log(density);
    if (z > s + 1) return detail::log_upper_gamma_ratio_continued_fraction(s, z);
    return log(q) - ((s - 1) * log(z) - z - boost::math::lgamma(s, detail::overflow_to_infinity_policy()));
}

/// ln erfc(z), exact where erfc(z) underflows.
template <class Real>
Real log_erfc(const Real& z) {
    using std::log;
    const Real value = boost::math::erfc(z);
    if (value >= detail::safe_log_threshold<Real>()) return log(value);
    // erfc(z) = Γ(1/2, z²)/√π for z > 0.
    return log_upper_incomplete_gamma(Real(0.5), z * z) -
           log(boost::math::constants::root_pi<Real>());
}

/// ln(erfc(a) − erfc(b)) for a ≤ b, without the cancellation of the plain
/// difference when a and b are close or both deep in a tail.
template <class Real>
Real log_erfc_difference(const Real& a, const Real& b) {
    using std::exp;
    using std::log;
    if (!(a <= b))
        detail::throw_invalid("log_erfc_difference", "b", "must not be below a = " +
                              detail::format_value(a), detail::format_value(b));
    if (a == b) return -std::numeric_limits<Real>::infinity();
    if (a < 0 && b > 0) return log(boost::math::erf(b) - boost::math::erf(a));
    if (b <= 0) return log_erfc_difference(Real(-b), Real(-a));  // erfc(a)−erfc(b) = erfc(−b)−erfc(−a)
    const Real la = log_erfc(a);
    const Real lb = log_erfc(b);
    if (lb - la < -boost::math::constants::ln_two<Real>()) return log_diff_exp(la, lb);
    // Close arguments: (2/√π) e^{-a²} ∫_0^{b−a} e^{-2as−s²} ds, an integrand within a
    // factor two of one over the interval, so a fixed Gauss–Legendre rule is exact.
    const Real h = b - a;
    const Real integral = boost::math::quadrature::gauss<Real, 30>::integrate(
        [&](const Real& s) { return exp(-s * (2 * a + s)); }, Real(0), h);
    return log(2 / boost::math::constants::root_pi<Real>()) - a * a + log(integral);
}

}  // namespace crushprob

#endif
