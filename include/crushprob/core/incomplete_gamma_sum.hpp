#ifndef CRUSHPROB_CORE_INCOMPLETE_GAMMA_SUM_HPP
#define CRUSHPROB_CORE_INCOMPLETE_GAMMA_SUM_HPP

/// \file
/// The upper incomplete gamma function of integer order by its finite sum,
/// Γ(n, z) = (n−1)! e^{−z} Σ_{j<n} z^j/j!, written relative to its integrand at z:
///   R(n, z) = Γ(n, z) / (e^{−z} z^{n−1}) = Σ_{j=0}^{n−1} (n−1)!/(n−1−j)! z^{−j}.
/// Every term is positive, so the sum loses nothing to cancellation, and it
/// needs neither ln Γ(n) nor a continued fraction: a few multiplications per term.

#include <crushprob/core/working_precision.hpp>

#include <boost/math/tools/precision.hpp>

#include <array>
#include <cmath>
#include <cstddef>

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

/// R(n, z) = Σ_{j<n} c_j w^j, w = 1/z, c_j = (n−1)!/(n−1−j)!, as a polynomial
/// with its coefficients formed once, for the many z of one order: the loop above
/// is a chain of n dependent multiplications (each waits for the last), where
/// four Horner chains in w⁴ run side by side. For z ≥ 1 every partial sum is
/// at most R(n, 1) < e (n−1)!, in range for n ≤ max_order; every coefficient and
/// w are positive, so the sum loses nothing to cancellation. Below z = 1 the loop.
/// Coefficients and sum are carried in the working precision (long double for
/// double): c_j and w^j each gather j roundings, which in double would reach
/// 50ε at Eq. 1's order 54.
template <class Real>
class integer_gamma_ratio_polynomial {
public:
    /// Largest order it holds (63! is 2e87: far inside double's range).
    static constexpr int max_order = 64;

    /// Serves nothing (order() is 0) unless 1 ≤ n ≤ max_order.
    explicit integer_gamma_ratio_polynomial(int n) : order_(n >= 1 && n <= max_order ? n : 0) {
        working c = 1;
        for (int j = 0; j < order_; ++j) {
            coefficient_[static_cast<std::size_t>(j)] = c;
            c *= working(order_ - 1 - j);
        }
    }
    /// The order n it serves, 0 for none.
    int order() const { return order_; }
    /// ln R(n, z) for z > 0.
    Real log_value(const Real& z) const {
        using std::log;
        if (!(z >= 1)) return log_upper_gamma_ratio_integer(order_, z);
        const working w = 1 / working(z), w2 = w * w, w4 = w2 * w2;
        // Coefficients past n − 1 are zero, so whole groups of four can be taken.
        working h0 = 0, h1 = 0, h2 = 0, h3 = 0;
        for (int group = (order_ + 3) / 4 - 1; group >= 0; --group) {
            const working* c = &coefficient_[static_cast<std::size_t>(4 * group)];
            h0 = h0 * w4 + c[0];
            h1 = h1 * w4 + c[1];
            h2 = h2 * w4 + c[2];
            h3 = h3 * w4 + c[3];
        }
        // h_k = Σ_i c_{4i+k} w^{4i}; R = Σ_k w^k h_k.
        return log(Real(h0 + w * h1 + w2 * (h2 + w * h3)));
    }

private:
    using working = working_precision_t<Real>;
    int order_;
    std::array<working, max_order> coefficient_{};
};

}  // namespace detail
}  // namespace crushprob

#endif
