#ifndef CRUSHPROB_STRENGTH_DETAIL_WEIBULL_MATH_HPP
#define CRUSHPROB_STRENGTH_DETAIL_WEIBULL_MATH_HPP

/// \file
/// The two-parameter Weibull distribution on [0, ∞), shared by the plain and
/// the size-scaled Weibull strength models. Arguments are checked by callers,
/// who call these in detail::working_precision_t of their Real.

#include <boost/math/special_functions/expm1.hpp>
#include <boost/math/special_functions/fpclassify.hpp>
#include <boost/math/special_functions/log1p.hpp>

#include <cmath>
#include <limits>

namespace crushprob {
namespace detail {

/// Density (m/λ) z^{m-1} e^{-z^m}, z = x/λ, evaluated as one exponential so
/// that z^{m-1} overflowing cannot spoil a product that is representable.
template <class Real>
Real weibull_pdf(const Real& shape, const Real& scale, const Real& x) {
    using std::exp;
    using std::log;
    using std::pow;
    if (x < 0 || (boost::math::isinf)(x)) return Real(0);
    if (x == 0) {
        // The limit of z^{m-1} at 0 depends on the sign of m - 1 only.
        if (shape < 1) return std::numeric_limits<Real>::infinity();
        if (shape == 1) return 1 / scale;
        return Real(0);
    }
    const Real z = x / scale;
    return shape / scale * exp((shape - 1) * log(z) - pow(z, shape));
}

/// 1 - e^{-z^m} through expm1, exact to the last digit for small z.
template <class Real>
Real weibull_cdf(const Real& shape, const Real& scale, const Real& x) {
    using std::pow;
    if (!(x > 0)) return Real(0);
    if ((boost::math::isinf)(x)) return Real(1);
    return -boost::math::expm1(-pow(x / scale, shape));
}

/// e^{-z^m}, the survival as such (never 1 - cdf): exact deep in the tail.
template <class Real>
Real weibull_survival(const Real& shape, const Real& scale, const Real& x) {
    using std::exp;
    using std::pow;
    if (!(x > 0)) return Real(1);
    if ((boost::math::isinf)(x)) return Real(0);
    return exp(-pow(x / scale, shape));
}

/// λ (-ln(1-p))^{1/m}, with ln(1-p) through log1p so small p keep their digits.
template <class Real>
Real weibull_quantile(const Real& shape, const Real& scale, const Real& p) {
    using std::pow;
    if (p == 0) return Real(0);
    if (p == 1) return std::numeric_limits<Real>::infinity();
    return scale * pow(-boost::math::log1p(-p), 1 / shape);
}

}  // namespace detail
}  // namespace crushprob

#endif
