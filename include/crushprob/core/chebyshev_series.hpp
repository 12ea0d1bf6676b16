#ifndef CRUSHPROB_CORE_CHEBYSHEV_SERIES_HPP
#define CRUSHPROB_CORE_CHEBYSHEV_SERIES_HPP

/// \file
/// Chebyshev interpolation at the Chebyshev–Lobatto points t_j = cos(jπ/n),
/// j = 0..n: the series Σ c_k T_k of the polynomial through given values, its
/// evaluation by Clenshaw's recurrence, and the Lebesgue constant that bounds
/// how errors of the values spread into the polynomial (docs/theory.md § 8).
///
/// The points of degree n are every other point of degree 2n, so a caller that
/// doubles the degree evaluates only the n new ones.

#include <boost/math/constants/constants.hpp>

#include <cmath>
#include <cstddef>
#include <utility>
#include <vector>

namespace crushprob {

/// cos(jπ/n) for j = 0..n (1 down to −1), as sin(π(n − 2j)/(2n)): the sine of a
/// small angle keeps the relative accuracy of the points near ±1, where the
/// cosine of an angle near 0 or π would round them to the same value.
template <class Real>
Real chebyshev_lobatto_point(std::size_t j, std::size_t n) {
    using std::sin;
    const Real numerator = Real(static_cast<long long>(n) - 2 * static_cast<long long>(j));
    return sin(boost::math::constants::half_pi<Real>() * numerator / Real(n));
}

/// An upper bound of the Lebesgue constant of interpolation at the n + 1
/// Chebyshev–Lobatto points: values off by at most δ give a polynomial off by at
/// most Λ_n δ on [−1, 1]. Λ_n ≤ 1 + (2/π) ln(n + 1) (Brutman 1997, for the
/// Chebyshev extrema).
template <class Real>
Real chebyshev_lebesgue_bound(std::size_t n) {
    using std::log;
    return 1 + 2 / boost::math::constants::pi<Real>() * log(Real(n + 1));
}

/// A Chebyshev series p(t) = Σ_{k=0}^{m} c_k T_k(t) on [−1, 1].
template <class Real>
class chebyshev_series {
public:
    chebyshev_series() = default;

    /// The interpolant of `values[j]` at t_j = cos(jπ/n), j = 0..n = values.size() − 1
    /// (at least two values): c_k = (2/n) Σ''_j v_j cos(jkπ/n), with c_0 and c_n
    /// halved, Σ'' halving the terms of j = 0 and j = n (the discrete cosine
    /// transform of type I, summed directly: n stays small here).
    static chebyshev_series interpolant(const std::vector<Real>& values) {
        const std::size_t n = values.size() - 1;
        // cos(mπ/n) for m = 0..2n−1, which covers jk mod 2n.
        std::vector<Real> cosine(2 * n);
        for (std::size_t m = 0; m <= n; ++m) cosine[m] = chebyshev_lobatto_point<Real>(m, n);
        for (std::size_t m = n + 1; m < 2 * n; ++m) cosine[m] = cosine[2 * n - m];
        std::vector<Real> c(n + 1);
        for (std::size_t k = 0; k <= n; ++k) {
            Real sum = (values[0] + (k % 2 == 0 ? values[n] : Real(-values[n]))) / 2;
            for (std::size_t j = 1; j < n; ++j) sum += values[j] * cosine[(j * k) % (2 * n)];
            c[k] = 2 * sum / Real(n);
        }
        c[0] /= 2;
        c[n] /= 2;
        return chebyshev_series(std::move(c));
    }

    /// \param coefficients c_0..c_m, at least one
    explicit chebyshev_series(std::vector<Real> coefficients) : c_(std::move(coefficients)) {}

    /// p(t) by Clenshaw's recurrence b_k = c_k + 2t b_{k+1} − b_{k+2}, p = c_0 + t b_1 − b_2.
    Real operator()(const Real& t) const {
        Real b1 = 0, b2 = 0;
        const Real two_t = 2 * t;
        for (std::size_t k = c_.size() - 1; k >= 1; --k) {
            const Real b0 = c_[k] + two_t * b1 - b2;
            b2 = b1;
            b1 = b0;
        }
        return c_[0] + t * b1 - b2;
    }

    /// The degree m (the number of coefficients less one).
    std::size_t degree() const { return c_.size() - 1; }
    /// c_0..c_m.
    const std::vector<Real>& coefficients() const { return c_; }
    /// Σ_{k>from} |c_k|: with |T_k| ≤ 1 on [−1, 1], a bound of what those terms add.
    Real tail_sum(std::size_t from) const {
        using std::abs;
        Real sum = 0;
        for (std::size_t k = from + 1; k < c_.size(); ++k) sum += abs(c_[k]);
        return sum;
    }
    /// Drops the highest coefficients while their sum stays within `budget`, and
    /// returns that sum: the truncated series is within it of this one on [−1, 1].
    Real truncate(const Real& budget) {
        using std::abs;
        Real dropped = 0;
        while (c_.size() > 1 && dropped + abs(c_.back()) <= budget) {
            dropped += abs(c_.back());
            c_.pop_back();
        }
        return dropped;
    }
    /// Σ k² |c_k|, a bound of |p'(t)| on [−1, 1] (|T_k'| ≤ k² there).
    Real derivative_bound() const {
        using std::abs;
        Real sum = 0;
        for (std::size_t k = 1; k < c_.size(); ++k) sum += Real(k) * Real(k) * abs(c_[k]);
        return sum;
    }

private:
    std::vector<Real> c_{Real(0)};
};

}  // namespace crushprob

#endif
