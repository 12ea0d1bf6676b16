#ifndef CRUSHPROB_SIZE_DETAIL_NORMAL_HPP
#define CRUSHPROB_SIZE_DETAIL_NORMAL_HPP

/// \file
/// Standard normal probabilities that keep their relative accuracy in both
/// tails and over short intervals.

#include <boost/math/constants/constants.hpp>
#include <boost/math/quadrature/gauss.hpp>
#include <boost/math/special_functions/erf.hpp>

#include <cmath>

namespace crushprob {
namespace detail {

template <class Real>
Real std_normal_pdf(const Real& z) {
    using std::exp;
    return exp(-z * z / 2) * boost::math::constants::one_div_root_two_pi<Real>();
}

/// Φ(z) = erfc(-z/√2)/2: accurate for z → -∞.
template <class Real>
Real std_normal_cdf(const Real& z) {
    return boost::math::erfc(-z / boost::math::constants::root_two<Real>()) / 2;
}

/// Q(z) = 1 - Φ(z) = erfc(z/√2)/2: accurate for z → +∞.
template <class Real>
Real std_normal_survival(const Real& z) {
    return boost::math::erfc(z / boost::math::constants::root_two<Real>()) / 2;
}

/// P(x < Z < x + h) for h >= 0, to a few ε relative (docs/theory.md § 7.9).
///
/// A difference of two cdf values loses digits when they are close:
/// - short intervals, h (1 + max|t|) <= 1: 20-point Gauss–Legendre of the
///   density, whose error there is below about 1e-44 relative (the rule's
///   constant is 1.6e-72 h^41 and the 40th derivative of the density, He₄₀ φ,
///   is at most ~1e28 φ or (h|t|)^40 φ / h^40 there);
/// - otherwise both ends on one side of 0: the difference of the tail
///   functions of that side, whose ratio is then at most e^{-0.19}, so that
///   rounding is amplified by 6 at most;
/// - ends on both sides of 0: the two erf values have opposite signs and add.
template <class Real>
Real std_normal_between(const Real& x, const Real& h) {
    using std::abs;
    const Real y = x + h;
    const Real reach = abs(x) > abs(y) ? abs(x) : abs(y);
    if (h * (1 + reach) <= 1) {
        auto density = [&x](const Real& u) { return std_normal_pdf<Real>(x + u); };
        return boost::math::quadrature::gauss<Real, 20>::integrate(density, Real(0), h);
    }
    if (x >= 0) return std_normal_survival(x) - std_normal_survival(y);
    if (y <= 0) return std_normal_cdf(y) - std_normal_cdf(x);
    const Real r2 = boost::math::constants::root_two<Real>();
    return (boost::math::erf(y / r2) - boost::math::erf(x / r2)) / 2;
}

}  // namespace detail
}  // namespace crushprob

#endif
