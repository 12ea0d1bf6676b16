#ifndef CRUSHPROB_SIZE_DETAIL_WORKING_PRECISION_HPP
#define CRUSHPROB_SIZE_DETAIL_WORKING_PRECISION_HPP

/// \file
/// The type in which a size model evaluates normal probabilities.
///
/// A truncated lognormal divides two probabilities that may each lie far
/// below 1e-300 (a truncation interval deep in a normal tail) although their
/// ratio is of order one; double models therefore compute them in long double,
/// whose exponent range holds them, as Boost.Math promotes double internally.

namespace crushprob {
namespace detail {

template <class Real>
struct size_working_precision {
    using type = Real;
};
template <>
struct size_working_precision<double> {
    using type = long double;
};
template <class Real>
using size_working_t = typename size_working_precision<Real>::type;

}  // namespace detail
}  // namespace crushprob

#endif
