#ifndef CRUSHPROB_STRENGTH_DETAIL_WORKING_PRECISION_HPP
#define CRUSHPROB_STRENGTH_DETAIL_WORKING_PRECISION_HPP

/// \file
/// The type in which a strength model evaluates an exponent.
///
/// Deep in a tail the survival is e^{-E} with E of several hundred (e^{-690}
/// is 1e-300); one rounding of E in double then costs E·ε ≈ 1e-13 relative.
/// Double models therefore carry such exponents in long double, as Boost.Math
/// promotes double internally by default; other types compute in themselves.

namespace crushprob {
namespace detail {

template <class Real>
struct strength_working_precision {
    using type = Real;
};
template <>
struct strength_working_precision<double> {
    using type = long double;
};
template <class Real>
using strength_working_t = typename strength_working_precision<Real>::type;

}  // namespace detail
}  // namespace crushprob

#endif
