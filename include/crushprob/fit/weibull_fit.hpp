#ifndef CRUSHPROB_FIT_WEIBULL_FIT_HPP
#define CRUSHPROB_FIT_WEIBULL_FIT_HPP

/// \file
/// Weibull maximum-likelihood fit of single-particle crushing strengths, with
/// Wald and likelihood-ratio confidence intervals and an Anderson–Darling test.

#include <crushprob/core/error.hpp>
#include <crushprob/strength/weibull.hpp>

#include <Eigen/Dense>

#include <boost/math/distributions/chi_squared.hpp>
#include <boost/math/distributions/normal.hpp>
#include <boost/math/tools/roots.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <random>
#include <string>
#include <utility>
#include <vector>

namespace crushprob {

/// Options of fit_weibull.
struct weibull_fit_options {
    /// Coverage of the confidence intervals, in (0, 1).
    double confidence_level = 0.95;
    /// Parametric-bootstrap replicates for an Anderson–Darling p-value exact up to Monte Carlo
    /// error; 0 (default) uses only the tabulated approximation.
    std::size_t bootstrap_replicates = 0;
    /// Seed of the bootstrap's std::mt19937_64.
    std::uint64_t bootstrap_seed = 20070101;
};

/// A two-sided confidence interval.
struct confidence_interval {
    /// Lower end, in the parameter's unit.
    double lower = 0;
    /// Upper end, in the parameter's unit.
    double upper = 0;
    /// True when value lies in [lower, upper].
    bool contains(double value) const { return lower <= value && value <= upper; }
};

/// Result of fit_weibull: h(Φ) = (m/s0)(Φ/s0)^{m−1} e^{−(Φ/s0)^m}.
struct weibull_fit_result {
    /// A result around the fitted model; fit_weibull fills the rest.
    explicit weibull_fit_result(const weibull_strength<double>& fitted) : model(fitted) {}
    /// The fitted strength model, ready for make_scene.
    weibull_strength<double> model;
    /// Shape (Weibull modulus) m, dimensionless.
    double shape = 0;
    /// Scale s0 [N], the 63.2 % strength.
    double scale = 0;
    /// Standard error of m from the observed Fisher information.
    double shape_standard_error = 0;
    /// Standard error of s0 [N] from the observed Fisher information.
    double scale_standard_error = 0;
    /// Inverse observed information in (m, s0); units 1, N, N².
    Eigen::Matrix2d covariance = Eigen::Matrix2d::Zero();
    /// Wald intervals on the log scale, m e^{±z SE(ln m)}: positive, and closer to nominal
    /// coverage than m ± z SE for small samples.
    confidence_interval shape_wald;
    confidence_interval scale_wald;  ///< [N], s0 e^{±z SE(s0)/s0}
    /// Profile-likelihood intervals {θ : 2(ℓ̂ − ℓ_p(θ)) ≤ χ²_{1, level}}, for m here and s0 below.
    confidence_interval shape_likelihood_ratio;
    confidence_interval scale_likelihood_ratio;  ///< [N]
    /// ℓ(m̂, ŝ0), with densities in 1/N.
    double log_likelihood = 0;
    /// Anderson–Darling A² of the sample against the fitted cdf.
    double anderson_darling = 0;
    /// A*² = A²(1 + 0.2/√n), the statistic of the parameters-estimated table.
    double anderson_darling_modified = 0;
    /// Approximate P(A*² ≥ observed) for a Weibull with both parameters estimated, interpolated
    /// (log-linear) in D'Agostino & Stephens' (1986) table; see anderson_darling_p_is_bound.
    double anderson_darling_p_value = 0;
    /// True when A*² lies outside the table: the p-value is then the bound 0.25 (p ≥ 0.25) or 0.01 (p ≤ 0.01).
    bool anderson_darling_p_is_bound = false;
    /// Parametric-bootstrap p-value of A² (NaN unless bootstrap_replicates > 0).
    double bootstrap_p_value = std::numeric_limits<double>::quiet_NaN();
    /// Kolmogorov–Smirnov D against the fitted cdf (no p-value: with estimated parameters the
    /// Kolmogorov distribution does not apply; use the bootstrap for one).
    double kolmogorov_smirnov = 0;
    /// Number of strengths n.
    std::size_t sample_count = 0;
};

namespace detail {

/// The sample in centred log form z_i = ln(x_i / x_ref), x_ref their geometric mean,
/// so (x/λ)^m = e^{m(z − η)} with η = ln(λ/x_ref) stays representable for any m.
struct weibull_log_sample {
    std::vector<double> z;
    double log_reference = 0;
    double z_max = 0;
    double n = 0;

    explicit weibull_log_sample(const std::vector<double>& x) {
        double sum = 0;
        for (double v : x) sum += std::log(v);
        log_reference = sum / static_cast<double>(x.size());
        for (double v : x) z.push_back(std::log(v) - log_reference);
        z_max = *std::max_element(z.begin(), z.end());
        n = static_cast<double>(x.size());
    }
    /// ln Σ e^{m(z_i − η)}, shifted by the largest term.
    double log_sum_exp(double m, double eta) const {
        double sum = 0;
        for (double v : z) sum += std::exp(m * (v - z_max));
        return std::log(sum) + m * (z_max - eta);
    }
    /// ℓ(m, η) = n ln m − n m η − n ln x_ref − Σ e^{m(z−η)}, using Σ z = 0.
    double log_likelihood(double m, double eta) const {
        return n * std::log(m) - n * m * eta - n * log_reference - std::exp(log_sum_exp(m, eta));
    }
    /// η̂(m) = (1/m) ln(mean e^{mz}).
    double best_eta(double m) const { return (log_sum_exp(m, 0) - std::log(n)) / m; }
    /// ℓ maximised over λ at fixed m.
    double profile_in_shape(double m) const {
        return n * std::log(m) - n * (log_sum_exp(m, 0) - std::log(n)) - n * log_reference - n;
    }
    /// ∂ℓ/∂m at fixed η: n/m − nη − Σ (z−η) e^{m(z−η)}, decreasing in m.
    double shape_score(double m, double eta) const {
        double sum = 0;
        for (double v : z) sum += (v - eta) * std::exp(m * (v - eta));
        return n / m - n * eta - sum;
    }
};

/// Root of a decreasing function on (0, ∞) that is positive near 0, by bracketing then TOMS 748.
template <class Decreasing>
double positive_root_of_decreasing(Decreasing function, double guess) {
    double lo = guess, hi = guess;
    while (!(function(lo) > 0)) { lo /= 2; if (lo < 1e-300) throw computation_error("crushprob: fit_weibull: no root bracket"); }
    while (!(function(hi) < 0)) { hi *= 2; if (hi > 1e300) throw computation_error("crushprob: fit_weibull: no root bracket"); }
    std::uintmax_t iterations = 200;
    const auto root = boost::math::tools::toms748_solve(function, lo, hi, boost::math::tools::eps_tolerance<double>(50), iterations);
    return (root.first + root.second) / 2;
}

/// The x where rise(x) = target, searched from `start` (where rise < target) outwards in the
/// direction of `step`, doubling the step until the target is bracketed.
template <class Rise>
double crossing(Rise rise, double start, double step, double target) {
    double inner = start, outer = start + step;
    int expansions = 0;
    while (rise(outer) < target) {
        inner = outer;
        step *= 2;
        outer = start + step;
        if (++expansions > 60) throw computation_error("crushprob: fit_weibull: likelihood interval does not close");
    }
    std::uintmax_t iterations = 200;
    auto shifted = [&](double x) { return rise(x) - target; };
    const auto root = boost::math::tools::toms748_solve(shifted, std::min(inner, outer), std::max(inner, outer),
                                                        boost::math::tools::eps_tolerance<double>(40), iterations);
    return (root.first + root.second) / 2;
}

/// Anderson–Darling A² and Kolmogorov–Smirnov D of ascending x against a Weibull(m, λ).
inline std::pair<double, double> weibull_edf_statistics(std::vector<double> x, double m, double lambda) {
    std::sort(x.begin(), x.end());
    const std::size_t n = x.size();
    std::vector<double> cumulative_hazard(n);  // y = (x/λ)^m, so ln(1 − F) = −y exactly
    for (std::size_t i = 0; i < n; ++i) cumulative_hazard[i] = std::pow(x[i] / lambda, m);
    double sum = 0, d = 0;
    const double nn = static_cast<double>(n);
    for (std::size_t i = 0; i < n; ++i) {
        const double log_f = std::log(-std::expm1(-cumulative_hazard[i]));
        const double log_survival_mirror = -cumulative_hazard[n - 1 - i];
        sum += (2.0 * static_cast<double>(i) + 1) * (log_f + log_survival_mirror);
        const double f = -std::expm1(-cumulative_hazard[i]);
        d = std::max({d, static_cast<double>(i + 1) / nn - f, f - static_cast<double>(i) / nn});
    }
    return {-nn - sum / nn, d};
}

/// P(A*² ≥ a) for a Weibull with estimated shape and scale: D'Agostino & Stephens (1986),
/// Table 4.17 (the extreme-value case), interpolated linearly in ln p.
inline double weibull_anderson_darling_p(double modified, bool& is_bound) {
    static const double statistic[5] = {0.474, 0.637, 0.757, 0.877, 1.038};
    static const double level[5] = {0.25, 0.10, 0.05, 0.025, 0.01};
    is_bound = modified < statistic[0] || modified > statistic[4];
    if (modified <= statistic[0]) return level[0];
    if (modified >= statistic[4]) return level[4];
    int k = 0;
    while (modified > statistic[k + 1]) ++k;
    const double t = (modified - statistic[k]) / (statistic[k + 1] - statistic[k]);
    return std::exp(std::log(level[k]) + t * (std::log(level[k + 1]) - std::log(level[k])));
}

/// Shape and scale MLE only (for the bootstrap).
inline std::pair<double, double> weibull_mle(const weibull_log_sample& sample) {
    // Score in m after profiling λ: 1/m − Σ z e^{mz}/Σ e^{mz}, decreasing since the weighted mean of z rises with m.
    auto score = [&](double m) {
        double weights = 0, weighted = 0;
        for (double v : sample.z) {
            const double w = std::exp(m * (v - sample.z_max));
            weights += w;
            weighted += w * v;
        }
        return 1 / m - weighted / weights;
    };
    double spread = 0;
    for (double v : sample.z) spread += v * v;
    const double guess = 1.2825 / std::sqrt(spread / sample.n);  // moment estimate: sd(ln x) = π/(√6 m)
    const double m = positive_root_of_decreasing(score, guess);
    return {m, std::exp(sample.log_reference + sample.best_eta(m))};
}

}  // namespace detail

/// Weibull maximum-likelihood fit of crushing strengths.
///
/// m̂ solves 1/m + mean(ln x) − Σ x^m ln x / Σ x^m = 0 (TOMS 748), then ŝ0 = (mean x^m)^{1/m}.
/// Errors come from the observed information; likelihood-ratio intervals from the profile
/// likelihood in each parameter. See docs/fitting.md.
/// \param strengths crushing forces Φ_i [N], finite and > 0, at least 3, not all equal
/// \param options confidence_level in (0, 1) of the intervals, and the number
/// (0: none) and seed of parametric-bootstrap replicates for the
/// Anderson–Darling p-value
/// \throws invalid_parameter naming the offending sample or option
inline weibull_fit_result fit_weibull(const std::vector<double>& strengths, const weibull_fit_options& options = {}) {
    const char* context = "fit_weibull";
    if (strengths.size() < 3)
        detail::throw_invalid(context, "strengths", "must hold at least 3 samples", std::to_string(strengths.size()));
    for (std::size_t i = 0; i < strengths.size(); ++i)
        if (!std::isfinite(strengths[i]) || !(strengths[i] > 0))
            detail::throw_invalid(context, "strengths", "must be finite and positive (sample " + std::to_string(i) + ")",
                                  detail::format_value(strengths[i]));
    if (!(options.confidence_level > 0 && options.confidence_level < 1))
        detail::throw_invalid(context, "confidence_level", "must lie in (0, 1)", detail::format_value(options.confidence_level));
    const detail::weibull_log_sample sample(strengths);
    if (!(sample.z_max > 1e-12))
        detail::throw_invalid(context, "strengths", "must not all be equal (the shape would be infinite)",
                              detail::format_value(strengths.front()));

    // Plain names, not a structured binding: C++17 lambdas cannot capture those.
    const std::pair<double, double> estimate = detail::weibull_mle(sample);
    const double m = estimate.first, lambda = estimate.second;
    const double eta = std::log(lambda) - sample.log_reference;
    const double n = sample.n;

    // Observed information at the MLE, with y = (x/λ)^m and L = ln(x/λ):
    // I_mm = n/m² + Σ y L², I_λλ = n m²/λ², I_mλ = −(m/λ) Σ y L.
    double sum_yl = 0, sum_yll = 0;
    for (double v : sample.z) {
        const double l = v - eta;
        const double y = std::exp(m * l);
        sum_yl += y * l;
        sum_yll += y * l * l;
    }
    Eigen::Matrix2d information;
    information << n / (m * m) + sum_yll, -(m / lambda) * sum_yl, -(m / lambda) * sum_yl, n * m * m / (lambda * lambda);
    const Eigen::Matrix2d covariance = information.inverse();

    weibull_fit_result result(weibull_strength<double>(m, lambda));
    result.shape = m;
    result.scale = lambda;
    result.covariance = covariance;
    result.shape_standard_error = std::sqrt(covariance(0, 0));
    result.scale_standard_error = std::sqrt(covariance(1, 1));
    result.sample_count = strengths.size();
    result.log_likelihood = sample.log_likelihood(m, eta);

    const double z = boost::math::quantile(boost::math::normal_distribution<double>(),
                                           (1 + options.confidence_level) / 2);
    const double log_shape_error = result.shape_standard_error / m;
    const double log_scale_error = result.scale_standard_error / lambda;
    result.shape_wald = {m * std::exp(-z * log_shape_error), m * std::exp(z * log_shape_error)};
    result.scale_wald = {lambda * std::exp(-z * log_scale_error), lambda * std::exp(z * log_scale_error)};

    // Likelihood-ratio intervals: the drop of the profile log-likelihood reaches χ²_{1,level}/2.
    const double drop = boost::math::quantile(boost::math::chi_squared_distribution<double>(1.0), options.confidence_level) / 2;
    const double best = result.log_likelihood;
    auto shape_drop = [&](double log_m) { return best - sample.profile_in_shape(std::exp(log_m)); };
    result.shape_likelihood_ratio = {std::exp(detail::crossing(shape_drop, std::log(m), -log_shape_error, drop)),
                                     std::exp(detail::crossing(shape_drop, std::log(m), log_shape_error, drop))};
    auto scale_drop = [&](double eta_value) {
        const double m_best = detail::positive_root_of_decreasing(
            [&](double shape) { return sample.shape_score(shape, eta_value); }, m);
        return best - sample.log_likelihood(m_best, eta_value);
    };
    result.scale_likelihood_ratio = {
        std::exp(sample.log_reference + detail::crossing(scale_drop, eta, -log_scale_error, drop)),
        std::exp(sample.log_reference + detail::crossing(scale_drop, eta, log_scale_error, drop))};

    const auto [a2, d] = detail::weibull_edf_statistics(strengths, m, lambda);
    result.anderson_darling = a2;
    result.kolmogorov_smirnov = d;
    result.anderson_darling_modified = a2 * (1 + 0.2 / std::sqrt(n));
    result.anderson_darling_p_value =
        detail::weibull_anderson_darling_p(result.anderson_darling_modified, result.anderson_darling_p_is_bound);

    if (options.bootstrap_replicates > 0) {
        // A² with estimated parameters is pivotal for the Weibull (a location-scale family in ln x),
        // so replicates drawn from the fitted model give its null distribution.
        std::mt19937_64 engine(options.bootstrap_seed);
        std::weibull_distribution<double> draw(m, lambda);
        std::size_t as_large = 0;
        std::vector<double> replicate(strengths.size());
        for (std::size_t b = 0; b < options.bootstrap_replicates; ++b) {
            for (double& v : replicate) v = draw(engine);
            const detail::weibull_log_sample resample(replicate);
            const auto [mb, lb] = detail::weibull_mle(resample);
            if (detail::weibull_edf_statistics(replicate, mb, lb).first >= a2) ++as_large;
        }
        result.bootstrap_p_value =
            (static_cast<double>(as_large) + 1) / (static_cast<double>(options.bootstrap_replicates) + 1);
    }
    return result;
}

}  // namespace crushprob

#endif
