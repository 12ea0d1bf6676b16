#ifndef CRUSHPROB_CORE_WORKING_PRECISION_HPP
#define CRUSHPROB_CORE_WORKING_PRECISION_HPP

/// \file
/// The type in which a model carries intermediate quantities whose rounding
/// would otherwise dominate its error.
///
/// Deep in a tail a survival is e^{-E} with E of several hundred (e^{-690} is
/// 1e-300); one rounding of E in double then costs E·ε ≈ 1e-13 relative. A
/// truncated distribution divides two probabilities that may each lie below
/// 1e-300 although their ratio is of order one. Double models therefore compute
/// such quantities in long double (as Boost.Math promotes double internally by
/// default), whose precision and exponent range cover both; other types compute
/// in themselves.

#include <cmath>
#include <type_traits>

namespace crushprob {
namespace detail {

template <class Real>
struct working_precision {
    using type = Real;
};
template <>
struct working_precision<double> {
    using type = long double;
};
template <class Real>
using working_precision_t = typename working_precision<Real>::type;

/// e^v for v in the working precision: for double, the double exponential of the
/// rounded v and one Taylor term for the rounding, v − (double)v, which ε|v|
/// relative would otherwise cost (1e-13 at v = −600); elsewhere exp itself.
template <class Real>
working_precision_t<Real> exp_of_working(const working_precision_t<Real>& v) {
    using std::exp;
    if constexpr (std::is_same_v<Real, double> && std::is_same_v<working_precision_t<Real>, long double>) {
        if (v > -700 && v < 700) {
            const double rounded = static_cast<double>(v);
            return static_cast<long double>(std::exp(rounded)) * (1 + (v - rounded));
        }
    }
    return exp(v);
}

}  // namespace detail
}  // namespace crushprob

#endif
