#ifndef CRUSHPROB_STRENGTH_DETAIL_CHECKS_HPP
#define CRUSHPROB_STRENGTH_DETAIL_CHECKS_HPP

/// \file
/// Argument checks shared by the strength models' member functions.

#include <crushprob/core/error.hpp>

#include <limits>

namespace crushprob {
namespace detail {

/// A strength Φ [N] may be ±∞ (the limits of pdf, cdf and survival are well
/// defined there); only NaN carries no meaning.
template <class Real>
void require_strength_argument(const char* model, const Real& phi) {
    require_not_nan(model, "phi", phi);
}

/// quantile(p) needs a probability; NaN fails the range test too.
template <class Real>
void require_probability(const char* model, const Real& p) {
    require_in_closed_range(model, "p", p, Real(0), Real(1));
}

/// Conditional models are defined for physical grains only: 0 < R < ∞ [m].
template <class Real>
void require_radius_argument(const char* model, const Real& radius) {
    require_positive(model, "R", radius);
}

/// +∞ of Real: the upper end of an unbounded support.
template <class Real>
Real infinity() {
    static_assert(std::numeric_limits<Real>::has_infinity,
                  "strength models with unbounded support need a Real with an infinity");
    return std::numeric_limits<Real>::infinity();
}

}  // namespace detail
}  // namespace crushprob

#endif
