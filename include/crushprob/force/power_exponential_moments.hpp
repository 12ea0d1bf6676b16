#ifndef CRUSHPROB_FORCE_POWER_EXPONENTIAL_MOMENTS_HPP
#define CRUSHPROB_FORCE_POWER_EXPONENTIAL_MOMENTS_HPP

/// \file
/// The excess moments of Eq. 1 in closed form, for an integer power b: with
/// w = cx and Q(w) = (w/c + a)^b = Σ_k q_k w^k, so that g(x) = e^{−d} Q(cx) e^{−cx},
///   T(y) = ∫_y^∞ (w^ν − y^ν) Q(w) e^{−w} dw = e^{−y} [y^ν D(y) + ν r_0 e^y Γ(ν, y)]
/// for ν > 0, where D has degree b − 1 and, like r_0, positive coefficients
/// (docs/theory.md, section 2.1). T is what a power-law strength of exponent
/// ν − 1 makes of Eq. 1 (Eq. 7 in closed form): every term is positive, so T
/// loses nothing to cancellation however small it is.

#include <crushprob/core/working_precision.hpp>

#include <boost/math/special_functions/fpclassify.hpp>
#include <boost/math/tools/precision.hpp>

#include <array>
#include <cmath>
#include <cstddef>
#include <limits>

namespace crushprob {
namespace detail {

/// D's coefficients and r_0 of T(y) for one (a, b, c, ν), formed once, in the
/// working precision (long double for double): like the survival's polynomial,
/// each coefficient gathers b roundings. With the scale e^{−d} c^{−ν−1} it gives
/// the excess moment of g itself, ∫_z^∞ (x^ν − z^ν) g(x) dx = scale · T(cz).
template <class Real>
class excess_moment_polynomial {
public:
    /// Largest power b it holds (b = 53 in Eq. 1).
    static constexpr int max_power = 63;
    using working = working_precision_t<Real>;

    /// Serves nothing (serves() is false).
    excess_moment_polynomial() = default;
    /// For g(x) = (x + a)^b e^{−cx−d} and the order ν > 0. Serves nothing unless b
    /// is an integer in [0, max_power] and every coefficient and the scale are
    /// finite, positive numbers of the working precision.
    excess_moment_polynomial(const Real& a, const Real& b, const Real& c, const Real& d, const Real& order)
        : order_(order), rate_(c), power_(b) {
        using std::exp;
        using std::floor;
        using std::log;
        using std::pow;
        if (!(order > 0) || !(b >= 0) || !(b <= max_power) || floor(b) != b) return;
        scale_ = exp(-working(d) - (working(order) + 1) * log(working(c)));
        if (!(scale_ > 0) || !(boost::math::isfinite)(scale_)) return;
        const int power = static_cast<int>(b);
        // q_b = c^{−b}; q_k = q_{k+1} (k+1) a c / (b−k) from C(b,k)/C(b,k+1) = (k+1)/(b−k).
        std::array<working, max_power + 1> q{};
        q[static_cast<std::size_t>(power)] = pow(working(c), working(-power));
        for (int k = power - 1; k >= 0; --k)
            q[static_cast<std::size_t>(k)] =
                q[static_cast<std::size_t>(k + 1)] * working(k + 1) * working(a) * working(c) / working(power - k);
        // r_j = q_j + (j+1+ν) r_{j+1} and d_j = (j+1) d_{j+1} + ν r_{j+1}, downward from
        // r_b = q_b, d_b = 0.
        const working nu(order);
        working r = q[static_cast<std::size_t>(power)], excess = 0;
        for (int j = power - 1; j >= 0; --j) {
            excess = working(j + 1) * excess + nu * r;
            r = q[static_cast<std::size_t>(j)] + (working(j + 1) + nu) * r;
            coefficient_[static_cast<std::size_t>(j)] = static_cast<Real>(excess);
        }
        gamma_weight_ = static_cast<Real>(nu * r);
        degree_ = power - 1;
        if (!((boost::math::isfinite)(gamma_weight_) && gamma_weight_ >= boost::math::tools::min_value<Real>())) {
            degree_ = -2;
            return;
        }
        for (int j = 0; j < power; ++j)
            if (!(boost::math::isfinite)(coefficient_[static_cast<std::size_t>(j)]) ||
                (coefficient_[static_cast<std::size_t>(j)] != 0 &&
                 coefficient_[static_cast<std::size_t>(j)] < boost::math::tools::min_value<Real>())) {
                degree_ = -2;
                return;
            }
    }

    /// Whether it holds the coefficients (b an integer within range, all finite).
    bool serves() const { return degree_ >= -1; }
    /// The order ν.
    const Real& order() const { return order_; }
    /// The decay rate c of g, which makes w = cx.
    const Real& rate() const { return rate_; }
    /// The power b of g.
    const Real& power() const { return power_; }
    /// e^{−d} c^{−ν−1}: the excess moment of g at z is scale() · T(cz).
    const working& scale() const { return scale_; }
    /// ν r_0, the weight of e^y Γ(ν, y) in e^y T(y).
    const Real& gamma_weight() const { return gamma_weight_; }
    /// D(y) for y ≥ 0, by four Horner chains in y⁴ (the coefficients past b − 1
    /// are zero, so whole groups of four can be taken): positive terms only. The
    /// chains run in Real, where long double's x87 arithmetic would cost four
    /// times the time for Eq. 1's 52 terms: positive terms keep the chains within
    /// about 2ε per step (26ε at b = 53, a bound the typical error stays far below),
    /// and y, y², y⁴ are formed in the working precision and rounded once, since
    /// D's relative sensitivity to y is up to its degree.
    Real polynomial(const working& y) const { return polynomial_at<1>({y})[0]; }
    /// ln D(y) for y ≥ 1, as (b − 1) ln y + ln Σ_i d_{b−1−i} y^{−i}: in range where
    /// D(y) itself is not (y beyond 1e6 for Eq. 1). −∞ for b = 0.
    Real log_polynomial(const Real& y) const {
        using std::log;
        if (degree_ < 0) return -std::numeric_limits<Real>::infinity();
        const Real inverse = 1 / y;
        Real sum = 0;
        for (int j = 0; j <= degree_; ++j) sum = sum * inverse + coefficient_[static_cast<std::size_t>(j)];
        return Real(degree_) * log(y) + log(sum);
    }
    /// D at several y at once, their chains interleaved: each chain waits on its
    /// own last step, so two ends cost little more than one.
    template <std::size_t N>
    std::array<Real, N> polynomial_at(const std::array<working, N>& y) const {
        std::array<Real, N> result{};
        if (degree_ < 0) return result;
        Real y1[N], y2[N], y3[N], y4[N], h0[N], h1[N], h2[N], h3[N];
        for (std::size_t i = 0; i < N; ++i) {
            const working square = y[i] * y[i];
            y1[i] = static_cast<Real>(y[i]);
            y2[i] = static_cast<Real>(square);
            y3[i] = static_cast<Real>(square * y[i]);
            y4[i] = static_cast<Real>(square * square);
            h0[i] = h1[i] = h2[i] = h3[i] = 0;
        }
        for (int group = degree_ / 4; group >= 0; --group) {
            const Real* c = &coefficient_[static_cast<std::size_t>(4 * group)];
            for (std::size_t i = 0; i < N; ++i) {
                h0[i] = h0[i] * y4[i] + c[0];
                h1[i] = h1[i] * y4[i] + c[1];
                h2[i] = h2[i] * y4[i] + c[2];
                h3[i] = h3[i] * y4[i] + c[3];
            }
        }
        for (std::size_t i = 0; i < N; ++i) result[i] = h0[i] + y1[i] * h1[i] + y2[i] * h2[i] + y3[i] * h3[i];
        return result;
    }

private:
    Real order_ = 0, rate_ = 0, power_ = 0;
    int degree_ = -2;  // b − 1; −2 when it serves nothing
    Real gamma_weight_ = 0;
    working scale_ = 0;
    // Four spare zeros so that the last Horner group never reads past the end.
    std::array<Real, max_power + 4> coefficient_{};
};

}  // namespace detail
}  // namespace crushprob

#endif
