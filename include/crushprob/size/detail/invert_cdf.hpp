#ifndef CRUSHPROB_SIZE_DETAIL_INVERT_CDF_HPP
#define CRUSHPROB_SIZE_DETAIL_INVERT_CDF_HPP

/// \file
/// Safeguarded Newton iteration for the I in [0, 1] where a cdf reaches p.

#include <crushprob/core/error.hpp>

#include <cmath>
#include <limits>
#include <string>

namespace crushprob {
namespace detail {

/// Solves residual(I) = 0 for I in [0, 1], where residual increases from
/// negative at 0 to non-negative at 1 and slope is its derivative, starting
/// from guess. Newton converges quadratically from a close guess; a step
/// leaving the current bracket is replaced by bisection, so a poor guess
/// costs iterations, never the answer. The residual is the caller's choice
/// so that it can keep its digits (cdf(I) - p, or 1 - p - survival(I) near 1).
/// \param p only quoted in the error message
/// \throws computation_error when 200 iterations do not converge
template <class Real, class Residual, class Slope>
Real invert_index_cdf(const char* model, const Residual& residual, const Slope& slope,
                      const Real& p, Real guess) {
    using std::abs;
    const Real tolerance = 4 * std::numeric_limits<Real>::epsilon();
    Real lo = 0;
    Real hi = 1;
    Real x = guess;
    if (!(x >= lo && x <= hi)) x = Real(0.5);
    for (int iteration = 0; iteration < 200; ++iteration) {
        const Real value = residual(x);
        if (value == 0) return x;
        if (value < 0)
            lo = x;
        else
            hi = x;
        const Real derivative = slope(x);
        Real next = derivative > 0 ? x - value / derivative : lo;
        if (!(next > lo && next < hi)) next = (lo + hi) / 2;
        if (abs(next - x) <= tolerance * abs(next) || hi - lo <= tolerance * abs(next)) return next;
        x = next;
    }
    throw computation_error(std::string("crushprob: ") + model +
                            ": quantile(p) did not converge, p = " + format_value(p));
}

}  // namespace detail
}  // namespace crushprob

#endif
