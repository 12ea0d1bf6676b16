#ifndef CRUSHPROB_CORE_INCOMPLETE_GAMMA_SUM_HPP
#define CRUSHPROB_CORE_INCOMPLETE_GAMMA_SUM_HPP

/// \file
/// The upper incomplete gamma function of integer order by its finite sum,
/// Γ(n, z) = (n−1)! e^{−z} Σ_{j<n} z^j/j!, written relative to its integrand at z:
///   R(n, z) = Γ(n, z) / (e^{−z} z^{n−1}) = Σ_{j=0}^{n−1} (n−1)!/(n−1−j)! z^{−j}.
/// Every term is positive, so the sum loses nothing to cancellation, and it
/// needs neither ln Γ(n) nor a continued fraction: a few multiplications per term.

#include <boost/math/tools/precision.hpp>

#include <cmath>

namespace crushprob {
namespace detail {

/// Largest order served by the sum: beyond it a term-by-term loop costs more than
/// the general algorithms (and Eq. 1's b = 53 is far below).
constexpr int max_integer_gamma_order = 400;

/// Whether s is an integer order the finite sum serves.
template <class Real>
bool is_integer_gamma_order(const Real& s) {
    using std::floor;
    return s >= 1 && s <= max_integer_gamma_order && floor(s) == s;
}

/// ln R(n, z) for integer n ≥ 1 and z > 0. The terms t_j = t_{j−1} (n−j)/z are
/// summed upward until the rest is provably below ε of the sum: for z ≫ n after
/// a few terms, for z ≲ n after all n of them.
template <class Real>
Real log_upper_gamma_ratio_integer(int n, const Real& z) {
    using std::log;
    const Real eps = boost::math::tools::epsilon<Real>();
    const Real inverse = 1 / z;
    Real term = 1, sum = 1;
    for (int j = 1; j < n; ++j) {
        term *= Real(n - j) * inverse;
        sum += term;
        // Once the ratio r = (n−j−1)/z of the next term is below one the ratios only
        // fall, so the rest sum to less than term·r/(1 − r): stop when that is below ε·sum.
        const Real next = Real(n - j - 1);
        if (next < z && term * next < eps * sum * (z - next)) break;
    }
    return log(sum);
}

}  // namespace detail
}  // namespace crushprob

#endif
