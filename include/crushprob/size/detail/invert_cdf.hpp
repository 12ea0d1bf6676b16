#ifndef CRUSHPROB_SIZE_DETAIL_INVERT_CDF_HPP
#define CRUSHPROB_SIZE_DETAIL_INVERT_CDF_HPP

/// \file
/// Safeguarded Newton iteration for I with cdf(I) = p on [0, 1].

#include <crushprob/core/error.hpp>

#include <cmath>
#include <limits>
#include <string>

namespace crushprob {
namespace detail {

/// Solves cdf(I) = p for I in [0, 1], starting from guess, with cdf increasing
/// and pdf its derivative. Newton converges quadratically from a close guess;
/// a step leaving the current bracket is replaced by bisection, so a poor
/// guess costs iterations, never the answer.
/// \throws computation_error when 200 iterations do not converge
template <class Real, class Cdf, class Pdf>
Real invert_index_cdf(const char* model, const Cdf& cdf, const Pdf& pdf, const Real& p,
                      Real guess) {
    using std::abs;
    const Real tolerance = 4 * std::numeric_limits<Real>::epsilon();
    Real lo = 0;
    Real hi = 1;
    Real x = guess;
    if (!(x >= lo && x <= hi)) x = Real(0.5);
    for (int iteration = 0; iteration < 200; ++iteration) {
        const Real residual = cdf(x) - p;
        if (residual == 0) return x;
        if (residual < 0)
            lo = x;
        else
            hi = x;
        const Real slope = pdf(x);
        Real next = slope > 0 ? x - residual / slope : lo;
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
