#ifndef CRUSHPROB_SHARED_TAIL_NEST_HPP
#define CRUSHPROB_SHARED_TAIL_NEST_HPP

/// \file
/// Eq. 13 for Eq. 11's force with a Weibull strength: the strength integral at
/// one radius index of the size integral, with the nodes above the force's
/// regime break shared by every radius index.
///
/// By parts the strength integral at radius index I is
///   ∫_0^∞ g(x | I) H(x F̄ | R(I)) dx,   H = 1 − e^{−(xF̄/λ(R))^m}.
/// Above the break x* = (u_b − I sin θ)/cos θ, with x = x* + t the force's
/// variable is u = u_b + t cos θ, so g = A2 e^{B2 u_b} e^{−βt} (β = −B2 cos θ)
/// is one function of t for every I: its nodes, weights and e^{−βt} are formed
/// once per F̄, and each (I, t) pair costs H alone: a cube and either a short
/// series or one exponential.
/// Below the break, x ∈ [0, x*], the Gaussian regime is integrated on its own
/// panels (x* moves with I). The error of each part is |K − G| of its panels,
/// the remainder beyond the shared nodes' end is bounded in closed form, and a
/// radius index whose estimate misses the tolerance reports it, for the caller
/// to integrate that index adaptively instead.

#include <crushprob/core/compensated_sum.hpp>
#include <crushprob/core/gauss_kronrod.hpp>
#include <crushprob/core/special_functions.hpp>
#include <crushprob/force/two_regime.hpp>

#include <boost/math/special_functions/expm1.hpp>
#include <boost/math/tools/precision.hpp>

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <type_traits>
#include <utility>

namespace crushprob {
namespace detail {

/// e^x for the inner loops. For double, free of branches and tables, so that
/// loops over nodes vectorise: x = n ln 2 + r with |r| ≤ ln 2/2 (ln 2 in two
/// parts, the first exact in products with n), 2^n from its bits, and e^r − 1 by
/// its Taylor series to r^13/13! (the first omitted term under 6e-18 of e^r) in
/// Estrin's scheme, as the node loops are bound by the latency of a Horner
/// chain; within 0.97ε of the exact value (checked to 2ε against 50 digits in
/// tests/unit/test_shared_tail_nest.cpp). For |x| ≤ 708 (n + 1023 is then a
/// normal exponent); `inner_exp` takes the C library's outside inner_exp_range.
/// Other types take std::exp.
///
/// In place: values[i] = after(e^{before(values[i])}), so that a caller's own
/// steps on either side run in the same pass.
template <class Before, class After>
void transformed_exps_within_range(double* values, std::size_t count, Before before, After after) {
    constexpr double log2e = 1.4426950408889634, ln2_hi = 6.93147180369123816490e-01,
                     ln2_lo = 1.90821492927058770002e-10;
    constexpr double shifter = 6755399441055744.0;  // 1.5·2^52: adding it rounds to an integer
    // The loop's body is the whole function, so that it vectorises wherever the
    // compiler declines to inline a call.
    for (std::size_t i = 0; i < count; ++i) {
        const double x = before(values[i]);
        const double shifted = x * log2e + shifter;
        const double n = shifted - shifter;
        const double r = (x - n * ln2_hi) - n * ln2_lo;
        // The low bits of `shifted` hold n in two's complement; n + 1023 in
        // [1, 2046] shifted into the exponent field is 2^n.
        std::int64_t n_bits;
        std::memcpy(&n_bits, &shifted, sizeof n_bits);
        const std::uint64_t bits = static_cast<std::uint64_t>(n_bits + 1023) << 52;
        double scale;
        std::memcpy(&scale, &bits, sizeof scale);
        const double r2 = r * r, r4 = r2 * r2, r8 = r4 * r4;
        const double low = r + r2 * (1.0 / 2 + r * (1.0 / 6)) +
                           r4 * ((1.0 / 24 + r * (1.0 / 120)) + r2 * (1.0 / 720 + r * (1.0 / 5040)));
        const double high = (1.0 / 40320 + r * (1.0 / 362880)) + r2 * (1.0 / 3628800 + r * (1.0 / 39916800)) +
                            r4 * (1.0 / 479001600 + r * (1.0 / 6227020800.0));
        values[i] = after((1 + (low + r8 * high)) * scale);
    }
}
inline void inner_exps_within_range(double* values, std::size_t count) {
    transformed_exps_within_range(values, count, [](double x) { return x; }, [](double e) { return e; });
}
/// The range |x| ≤ inner_exp_range where the loops' exponential is taken without
/// a check (inside its |x| ≤ 708, with a margin).
constexpr double inner_exp_range = 700;

inline double inner_exp_within_range(double x) {
    inner_exps_within_range(&x, 1);
    return x;
}
template <class Real>
Real inner_exp(const Real& x) {
    using std::exp;
    return exp(x);
}
inline double inner_exp(double x) {
    if (!(x >= -inner_exp_range && x <= inner_exp_range)) return std::exp(x);
    return inner_exp_within_range(x);
}

/// 1 − e^{−h} for 0 ≤ h ≤ 1/2 in double by its Taylor series to h^15/15!, whose
/// first omitted term is under 2e-18 of the sum: h q(h), q by Estrin's scheme.
inline double weibull_cdf_series(double h) {
    constexpr double a[15] = {1.0,
                              -1.0 / 2,
                              1.0 / 6,
                              -1.0 / 24,
                              1.0 / 120,
                              -1.0 / 720,
                              1.0 / 5040,
                              -1.0 / 40320,
                              1.0 / 362880,
                              -1.0 / 3628800,
                              1.0 / 39916800,
                              -1.0 / 479001600,
                              1.0 / 6227020800.0,
                              -1.0 / 87178291200.0,
                              1.0 / 1307674368000.0};
    const double h2 = h * h, h4 = h2 * h2, h8 = h4 * h4;
    const double p01 = a[0] + a[1] * h, p23 = a[2] + a[3] * h, p45 = a[4] + a[5] * h, p67 = a[6] + a[7] * h;
    const double p89 = a[8] + a[9] * h, p1011 = a[10] + a[11] * h, p1213 = a[12] + a[13] * h;
    const double q0 = (p01 + p23 * h2) + (p45 + p67 * h2) * h4;
    const double q1 = (p89 + p1011 * h2) + (p1213 + a[14] * h2) * h4;
    return h * (q0 + q1 * h8);
}

/// From this hazard on, 1 − e^{−h} rounds to 1 in double: e^{−38} = 3.1e-17 is
/// under half the spacing of doubles below 1 (2^{−54} = 5.6e-17).
constexpr double saturated_hazard = 38;

/// 1 − e^{−h} for h ≥ 0, the Weibull cdf of cumulative hazard h. For double,
/// where the glibc expm1 costs about 70 instructions: above h = 1/2 as
/// 1 − e^{−h} (e^{−h} ≤ 0.61 there, so the difference loses under one bit), 1
/// from saturated_hazard on, and below 1/2 by its series.
template <class Real>
Real weibull_cdf_of_hazard(const Real& h) {
    return -boost::math::expm1(Real(-h));
}
inline double weibull_cdf_of_hazard(double h) {
    if (h >= saturated_hazard) return 1;
    if (h > 0.5) return 1 - inner_exp(-h);
    return weibull_cdf_series(h);
}

/// How many of the non-decreasing values are below `bound` (or at most it,
/// `inclusive`), by bisection whose steps select rather than branch: the
/// panel's hazards cross a bound at an index no branch predictor can learn.
template <std::size_t N>
std::size_t count_rising_below(const std::array<double, N>& values, double bound, bool inclusive) {
    std::size_t count = 0;
    std::size_t step = 1;
    while (2 * step <= N) step *= 2;
    for (; step > 0; step /= 2) {
        const std::size_t next = count + step;
        if (next <= N) {
            const double v = values[next - 1];
            count = (inclusive ? v <= bound : v < bound) ? next : count;
        }
    }
    return count;
}

/// The cdfs, in place, of hazards that do not decrease (a panel's nodes in
/// ascending order; +∞ allowed, NaN not): for double the same two forms as
/// weibull_cdf_of_hazard, each in a loop of its own without branches, which
/// vectorises (the hazards cross h = 1/2 once), and 1 from saturated_hazard on,
/// without the exponential.
template <class Real, std::size_t N>
void weibull_cdfs_of_rising_hazards(std::array<Real, N>& values) {
    for (auto& v : values) v = weibull_cdf_of_hazard(v);
}
template <std::size_t N>
void weibull_cdfs_of_rising_hazards(std::array<double, N>& values) {
    const std::size_t series_end = count_rising_below(values, 0.5, true);
    const std::size_t exp_end = count_rising_below(values, saturated_hazard, false);
    for (std::size_t j = 0; j < series_end; ++j) values[j] = weibull_cdf_series(values[j]);
    transformed_exps_within_range(
        values.data() + series_end, exp_end - series_end, [](double h) { return -h; }, [](double e) { return 1 - e; });
    for (std::size_t j = exp_end; j < N; ++j) values[j] = 1;
}

/// e^v, in place, at the N values: for double, where all lie within
/// ±inner_exp_range, in one loop without branches, which vectorises. A caller
/// that has bounded the values so says so (`known_within_range`) and skips the
/// check.
template <class Real, std::size_t N>
void inner_exps(std::array<Real, N>& values, bool /*known_within_range*/ = false) {
    for (auto& v : values) v = inner_exp(v);
}
template <std::size_t N>
void inner_exps(std::array<double, N>& values, bool known_within_range = false) {
    if (!known_within_range) {
        bool within = true;
        for (const double v : values) within &= (v >= -inner_exp_range) & (v <= inner_exp_range);
        if (!within) {
            for (auto& v : values) v = inner_exp(v);
            return;
        }
    }
    inner_exps_within_range(values.data(), N);
}

/// The Weibull cdf of Φ = x F̄ at one radius as a function of the normalised
/// force x: 1 − e^{−(x r)^m} with r = F̄/λ formed once per radius (the models
/// divide by λ, and form it with a power, at every call).
template <class Real>
struct weibull_cdf_in_force {
    Real rate = 0, shape = 1;
    int integer_shape = 0;  // m when it is a small integer (a product beats pow), else 0

    weibull_cdf_in_force(const Real& mean_force, const Real& scale, const Real& m)
        : rate(mean_force / scale), shape(m), integer_shape(small_integer(m)) {}

    /// (r(x_0 + t_i))^m at the N points t, the shape's dispatch outside the
    /// loops so that they vectorise. Uncapped: weibull_cdfs_of_rising_hazards
    /// writes 1 from saturated_hazard on, +∞ included, without an exponential.
    template <std::size_t N>
    void hazards_at(const Real& x0, const Real* t, std::array<Real, N>& out) const {
        if (integer_shape == 3) {
            for (std::size_t i = 0; i < N; ++i) {
                const Real z = (x0 + t[i]) * rate;
                out[i] = z * z * z;
            }
        } else {
            for (std::size_t i = 0; i < N; ++i) out[i] = hazard(Real(x0 + t[i]));
        }
    }

    /// (x r)^m, the cumulative hazard; an upper bound of the cdf too.
    Real hazard(const Real& x) const {
        using std::pow;
        const Real z = x * rate;
        if (integer_shape == 3) return z * z * z;
        if (integer_shape > 0) {
            Real p = z;
            for (int k = 1; k < integer_shape; ++k) p *= z;
            return p;
        }
        return pow(z, shape);
    }
    Real operator()(const Real& x) const { return weibull_cdf_of_hazard(hazard(x)); }

private:
    static int small_integer(const Real& m) {
        using std::floor;
        return m >= 1 && m <= 8 && floor(m) == m ? static_cast<int>(m) : 0;
    }
};

/// The Kronrod nodes of t ∈ [0, end] above the break, graded from t = 0 (the
/// first panel `first` wide, each next 4 times wider, the last cut at `end`),
/// with the Kronrod and embedded Gauss weights multiplied by the half width and
/// by e^{−βt}: the exponential regime up to its constant factor. Panels are
/// bisected by `calibrate_shared_tail` where the integrand at some radius wants it.
template <class Real, unsigned N, std::size_t Capacity = 12>
struct shared_tail_nodes {
    std::array<Real, N * Capacity> t{}, kronrod{}, gauss{};
    std::array<Real, Capacity> lower{}, upper{};
    std::size_t panels = 0;
    Real beta = 0, end = 0;

    shared_tail_nodes(const Real& decay_rate, const Real& first, const Real& end_) : beta(decay_rate) {
        Real a = 0, width = first;
        while (a < end_ && panels < Capacity / 2) {
            const Real b = end_ - a > width && panels + 1 < Capacity / 2 ? Real(a + width) : end_;
            form(panels++, a, b);
            a = b;
            width *= 4;
        }
        end = a;
    }

    /// Bisects panel p into itself and a new last panel; false when full.
    bool split(std::size_t p) {
        if (panels == Capacity) return false;
        const Real a = lower[p], b = upper[p], mid = (a + b) / 2;
        if (!(mid > a && mid < b)) return false;
        form(p, a, mid);
        form(panels++, mid, b);
        return true;
    }

private:
    // Each panel's nodes in the rule's ascending order, so that the hazards at
    // them rise (weibull_cdfs_of_rising_hazards).
    void form(std::size_t p, const Real& a, const Real& b) {
        using std::exp;
        const auto& rule = kronrod_rule<Real, N>::get();
        lower[p] = a;
        upper[p] = b;
        const Real centre = (a + b) / 2, half = (b - a) / 2;
        for (unsigned i = 0; i < N; ++i) {
            const std::size_t j = p * N + i;
            t[j] = centre + half * rule.node[i];
            const Real decay = exp(-beta * t[j]);
            kronrod[j] = half * rule.kronrod[i] * decay;
            gauss[j] = half * rule.gauss[i] * decay;
        }
    }
};

/// The Kronrod sums and |K − G| of every shared panel for the cdf at one radius:
/// a calibration leaves them, and the size integral's node at that radius takes
/// them instead of evaluating the panels again, while no later calibration has
/// split a panel (`panels` still the tail's count).
template <class Real, std::size_t Capacity = 12>
struct shared_tail_sums {
    std::array<Real, Capacity> value{}, error{};
    std::size_t panels = 0;
};

/// The Kronrod sum and |K − G| of panel p of the shared nodes for the cdf at one
/// radius, whose exponential regime starts at x_tail, into `sums`.
template <class Real, unsigned N, std::size_t Capacity, class Cdf>
void evaluate_shared_tail_panel(const shared_tail_nodes<Real, N, Capacity>& tail, std::size_t p, const Real& x_tail,
                                const Cdf& cdf, shared_tail_sums<Real, Capacity>& sums) {
    using std::abs;
    std::array<Real, N> values;
    cdf.hazards_at(x_tail, &tail.t[p * N], values);
    weibull_cdfs_of_rising_hazards(values);
    Real k_sum = 0, g_sum = 0;
    for (unsigned i = 0; i < N; ++i) {
        k_sum += tail.kronrod[p * N + i] * values[i];
        g_sum += tail.gauss[p * N + i] * values[i];
    }
    sums.value[p] = k_sum;
    sums.error[p] = abs(k_sum - g_sum);
}

/// Bisects the shared panels of largest |K − G| until their sum is within
/// `tolerance` of their value for the cdf at one radius (or the set is full),
/// leaving the panels' sums at that radius in `sums`. Returns the evaluations
/// spent.
template <class Real, unsigned N, std::size_t Capacity, class Cdf>
std::size_t calibrate_shared_tail(shared_tail_nodes<Real, N, Capacity>& tail, const Real& x_tail, const Cdf& cdf,
                                  const Real& tolerance, shared_tail_sums<Real, Capacity>& sums) {
    auto evaluate = [&](std::size_t p) { evaluate_shared_tail_panel(tail, p, x_tail, cdf, sums); };
    for (std::size_t p = 0; p < tail.panels; ++p) evaluate(p);
    std::size_t evaluations = tail.panels * N;
    for (;;) {
        sums.panels = tail.panels;
        Real sum = 0, total = 0;
        std::size_t worst = 0;
        for (std::size_t p = 0; p < tail.panels; ++p) {
            sum += sums.value[p];
            total += sums.error[p];
            if (sums.error[p] > sums.error[worst]) worst = p;
        }
        if (!(total > tolerance * sum) || !tail.split(worst)) return evaluations;
        evaluate(worst);
        evaluate(tail.panels - 1);
        evaluations += 2 * N;
    }
}

/// Bounds of ∫_T^∞ e^{−βt} H(x_tail + t) dt, the part beyond the shared nodes:
/// H rises, so it is at least e^{−βT} H(x_T)/β, and at most
/// e^{−βT} min(1/β, ∫_0^∞ e^{−βs} (r(x_T + s))^m ds) since H ≤ 1 and H ≤ its
/// hazard, with (x_T + s)^m ≤ x_T^m e^{ms/x_T} where β x_T > m. Their midpoint
/// is added to the integral and their half distance to its error.
template <class Real>
struct tail_remainder {
    Real value = 0, error = 0;
};
template <class Real, class Cdf>
tail_remainder<Real> shared_tail_remainder(const Real& beta, const Real& end, const Real& x_tail, const Cdf& cdf,
                                           const Real& shape) {
    using std::exp;
    const Real x_end = x_tail + end;
    const Real decay = exp(-beta * end);
    Real upper = decay / beta;
    if (beta * x_end > shape) {
        const Real by_hazard = decay * cdf.hazard(x_end) / (beta - shape / x_end);
        if (by_hazard < upper) upper = by_hazard;
    }
    Real lower = decay * cdf(x_end) / beta;
    if (lower > upper) lower = upper;  // rounding only: H ≤ its hazard
    return {Real((lower + upper) / 2), Real((upper - lower) / 2)};
}

/// Where the shared nodes may end: the least T at which the remainder's error
/// is `share` of a lower bound of the integral above the break,
/// ∫_0^T e^{−βt} H dt ≥ H(x_tail + 1/β) (e^{−1} − e^{−βT})/β (H rises with t).
/// Found by steps of ln(ratio/share)/β from 2/β; at most `longest`.
template <class Real, class Cdf>
Real shared_tail_end(const Real& beta, const Real& x_tail, const Cdf& cdf, const Real& shape, const Real& share,
                     const Real& longest) {
    using std::exp;
    using std::log;
    const Real rise = cdf(Real(x_tail + 1 / beta));
    Real end = 2 / beta, previous = 0;
    for (int k = 0; k < 32 && end < longest; ++k) {
        const Real lower = rise * (exp(Real(-1)) - exp(-beta * end)) / beta;
        const Real ratio = shared_tail_remainder(beta, end, x_tail, cdf, shape).error / lower;
        if (!(ratio > share) || !(boost::math::isfinite)(ratio)) break;  // no rise: the caller's check decides
        previous = end;
        end += log(Real(ratio / share)) / beta;
        if (!(end > previous)) break;
    }
    return end < longest ? end : longest;
}

/// g(x | I) H(x) below the break, the Gaussian regime e^{ln(A1/σ√2π) − z²/2}
/// with z = (x cos θ + u0 − μ)/σ, at a panel's nodes (panel_set takes
/// `values_at`), where the exponentials and the cdf run in loops of their own
/// that vectorise.
template <class Real, class Cdf>
struct gaussian_regime_integrand {
    Real cos_theta, u0, mu, inverse_sigma, log_gauss;
    const Cdf& cdf;

    Real exponent(const Real& x) const {
        const Real z = (x * cos_theta + u0 - mu) * inverse_sigma;
        return Real(log_gauss - z * z / 2);
    }
    /// At nodes in ascending order.
    template <std::size_t N>
    void values_at(const std::array<Real, N>& x, std::array<Real, N>& values) const {
        std::array<Real, N> gauss;
        for (std::size_t i = 0; i < N; ++i) gauss[i] = exponent(x[i]);
        // The exponent is concave in x and at most log_gauss, so its ends bound it
        // below: no check at every node.
        inner_exps(gauss, log_gauss <= inner_exp_range && gauss[0] >= -inner_exp_range &&
                              gauss[N - 1] >= -inner_exp_range);
        cdf.hazards_at(Real(0), x.data(), values);
        weibull_cdfs_of_rising_hazards(values);
        for (std::size_t i = 0; i < N; ++i) values[i] *= gauss[i];
    }
};

/// The strength integral at one radius index, its estimated absolute error and
/// cost; `converged` is false where the estimate misses the tolerance or the
/// value is not a normal number well above underflow (the caller then
/// integrates that index by the adaptive, log-space-capable path).
template <class Real>
struct shared_tail_integral {
    Real value = 0, error = 0;
    std::size_t evaluations = 0;
    bool converged = false;
};

/// ∫_0^∞ g(x | I) H(x) dx for Eq. 11's g at the radius index whose offset of u
/// is u0 = I sin θ, divided by the conditional mass e^{log_norm} (log_norm = 0
/// for the model as printed), with the shared nodes above the break; their sums
/// at this radius are taken from `calibrated` where a calibration left them
/// (their evaluations counted there).
template <unsigned NBelow, class Real, unsigned N, std::size_t Capacity, class Cdf>
shared_tail_integral<Real> shared_tail_strength_integral(const two_regime_terms<Real>& terms,
                                                         const shared_tail_nodes<Real, N, Capacity>& tail,
                                                         const Real& u0, const Real& log_norm, const Cdf& cdf,
                                                         const Real& shape, const Real& tolerance,
                                                         const shared_tail_sums<Real, Capacity>* calibrated = nullptr) {
    shared_tail_integral<Real> out;
    const Real x_break = (terms.u_break - u0) / terms.cos_theta;
    const Real x_tail = x_break > 0 ? x_break : Real(0);
    const Real u_tail = x_break > 0 ? terms.u_break : u0;
    // The exponential regime's factor at x_tail, A2 e^{B2 u}: e^{−βt} is in the weights.
    const Real factor = terms.exponential_density(u_tail, log_norm);
    // The sum over panels compensated, each panel's sum over its nodes not:
    // compensating those too changed no result of the benchmark's 30 points and
    // cost 7 % more instructions per Eq. 13 point.
    shared_tail_sums<Real, Capacity> fresh;
    const shared_tail_sums<Real, Capacity>* sums = calibrated;
    if (!(calibrated && calibrated->panels == tail.panels)) {
        for (std::size_t p = 0; p < tail.panels; ++p) evaluate_shared_tail_panel(tail, p, x_tail, cdf, fresh);
        fresh.panels = tail.panels;
        out.evaluations = tail.panels * N;
        sums = &fresh;
    }
    compensated_sum<Real> tail_sum;
    Real tail_error = 0;
    for (std::size_t p = 0; p < tail.panels; ++p) {
        tail_sum.add(sums->value[p]);
        tail_error += sums->error[p];
    }
    const auto remainder = shared_tail_remainder(tail.beta, tail.end, x_tail, cdf, shape);
    tail_sum.add(remainder.value);
    const Real tail_value = factor * tail_sum.value();
    tail_error *= factor;
    // The Gaussian regime below the break, on its own panels.
    Real sum = tail_value;
    Real error = tail_error + factor * remainder.error;
    if (x_break > 0 && terms.log_gauss > -std::numeric_limits<Real>::infinity()) {
        const gaussian_regime_integrand<Real, Cdf> f{terms.cos_theta, u0, terms.mu, Real(1 / terms.sigma),
                                                     Real(terms.log_gauss - log_norm), cdf};
        panel_set<Real, NBelow, 16> below;
        below.add(f, Real(0), x_break);
        // Refining below the break cannot help where the part above misses already.
        if (!(error > tolerance * (tail_value + below.value()) / 2)) below.refine(f, tolerance, tail_value, error);
        out.evaluations += below.evaluations();
        sum += below.value();
        error += below.error();
    }
    out.value = sum;
    out.error = error;
    out.converged = (boost::math::isfinite)(sum) && sum >= safe_log_threshold<Real>() && error <= tolerance * sum;
    return out;
}

}  // namespace detail
}  // namespace crushprob

#endif
