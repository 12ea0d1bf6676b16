#ifndef CRUSHPROB_FIT_FORCE_FITS_HPP
#define CRUSHPROB_FIT_FORCE_FITS_HPP

/// \file
/// Fits of the max-force pdfs of Eqs. 1, 2 and 11 to histograms of f = F/F̄,
/// by weighted least squares of the bin counts against the model's integral
/// over each bin, with Poisson variances (see docs/fitting.md).

#include <crushprob/core/error.hpp>
#include <crushprob/fit/detail/poisson_fit.hpp>
#include <crushprob/fit/histogram.hpp>
#include <crushprob/fit/least_squares.hpp>
#include <crushprob/force/exponential_tail.hpp>
#include <crushprob/force/power_exponential.hpp>
#include <crushprob/force/two_regime.hpp>

#include <Eigen/Dense>

#include <boost/math/constants/constants.hpp>
#include <boost/math/quadrature/gauss.hpp>
#include <boost/math/special_functions/gamma.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace crushprob {

/// A fitted force model with its parameters, errors and goodness of fit.
/// `model` plugs straight into make_scene.
template <class Model>
struct force_fit_result {
    /// The fitted pdf, evaluated as fitted (call normalised() for mass one).
    Model model;
    /// The model's parameters in its constructor's parametrisation, with standard errors.
    std::vector<fitted_parameter> parameters;
    /// Covariance of `parameters`, same order.
    Eigen::MatrixXd covariance;
    /// Pearson χ² of the final fit.
    goodness_of_fit goodness;
    /// The final Levenberg–Marquardt pass, in the internal parametrisation (docs/fitting.md).
    least_squares_result least_squares;
    /// Reweighting passes used.
    std::size_t passes = 0;

    /// The parameter called `name`. \throws invalid_parameter for an unknown name
    const fitted_parameter& parameter(const std::string& name) const {
        for (const auto& p : parameters)
            if (p.name == name) return p;
        detail::throw_invalid("force_fit_result", "name", "must name a fitted parameter", name);
    }
};

/// Options of fit_power_exponential.
struct power_exponential_fit_options : force_fit_options {
    /// Starting point; by default a shifted gamma matched to the samples' mean, variance and skewness.
    std::optional<power_exponential_force<double>> initial_guess;
};

/// Options of fit_exponential_tail.
struct exponential_tail_fit_options : force_fit_options {
    /// Starting point; by default the unbinned maximum likelihood of the samples above the first fitted edge.
    std::optional<exponential_tail_force<double>> initial_guess;
};

/// Options of fit_two_regime.
struct two_regime_fit_options : force_fit_options {
    /// Break u_break between the regimes, held fixed (the paper's 0.9).
    double u_break = 0.9;
    /// Starting point (its u_break is ignored); by default the paper's Eq. 11 values.
    std::optional<two_regime_force<double>> initial_guess;
};

namespace detail {

/// ln g of Eq. 1 in the fitting parametrisation θ = (m, ln s, ln κ, ln K): mode m, width s
/// (1/√curvature of ln g at the mode), skewness κ = 1/√b and peak density K:
///   ln g(f) = ln K + (ln(1+x) − x)/κ², x = κ (f − m)/s.
/// It is Eq. 1 with a = s/κ − m, b = 1/κ², c = 1/(κ s); near the mode it is
/// Gaussian whatever κ, which removes the a–b–c ridge that stalls a direct fit.
inline double power_exponential_log_pdf(const Eigen::VectorXd& theta, double f) {
    const double kappa = std::exp(theta[2]);
    const double x = kappa * (f - theta[0]) / std::exp(theta[1]);
    if (!(x > -1)) return std::numeric_limits<double>::quiet_NaN();
    // ln(1+x) − x loses digits to cancellation for small x; the series does not.
    const double shape = std::abs(x) < 1e-4 ? x * x * (-0.5 + x * (1.0 / 3 - x / 4)) : std::log1p(x) - x;
    return theta[3] + shape / (kappa * kappa);
}

/// (a, b, c, d) of Eq. 1 from θ.
inline Eigen::VectorXd power_exponential_natural(const Eigen::VectorXd& theta) {
    const double m = theta[0], s = std::exp(theta[1]), kappa = std::exp(theta[2]);
    const double b = 1 / (kappa * kappa), c = 1 / (kappa * s), a = s / kappa - m;
    const double d = b * std::log(s / kappa) - c * m - theta[3];
    Eigen::VectorXd out(4);
    out << a, b, c, d;
    return out;
}

inline Eigen::VectorXd power_exponential_internal(const power_exponential_force<double>& g) {
    if (!(g.b() > 0)) throw_invalid("fit_power_exponential", "initial_guess.b", "must be positive", format_value(g.b()));
    const double kappa = 1 / std::sqrt(g.b());
    const double peak_shift = g.b() / g.c();  // m + a
    const double m = peak_shift - g.a();
    const double s = kappa * peak_shift;
    Eigen::VectorXd theta(4);
    theta << m, std::log(s), std::log(kappa), 0.0;
    theta[3] = g.b() * std::log(peak_shift) - g.c() * m - g.d();
    return theta;
}

/// A shifted gamma, f + a ~ Γ(b+1, c), matched to the first three moments.
inline power_exponential_force<double> power_exponential_from_moments(const std::vector<double>& f) {
    double mean = 0;
    for (double x : f) mean += x;
    mean /= static_cast<double>(f.size());
    double m2 = 0, m3 = 0;
    for (double x : f) {
        const double dx = x - mean;
        m2 += dx * dx;
        m3 += dx * dx * dx;
    }
    m2 /= static_cast<double>(f.size());
    m3 /= static_cast<double>(f.size());
    if (!(m2 > 0)) throw_invalid("fit_power_exponential", "histogram", "must have samples that are not all equal", "variance 0");
    const double skewness = std::max(m3 / std::pow(m2, 1.5), 0.05);
    double shape = 4 / (skewness * skewness);  // b + 1
    double rate = std::sqrt(shape / m2);
    double a = shape / rate - mean;
    if (a < 0.05) {  // skewed beyond a gamma with a ≥ 0: keep a small shift, match mean and variance
        a = 0.05;
        shape = (mean + a) * (mean + a) / m2;
        rate = (mean + a) / m2;
    }
    const double b = std::max(shape - 1, 0.5);
    const double d = -(shape * std::log(rate) - boost::math::lgamma(shape) - rate * a);
    return power_exponential_force<double>(a, b, rate, d);
}

/// ∫ over [lower, upper] of exp(log_pdf) by 8-point Gauss–Legendre (bins are narrow
/// against the pdf's curvature scale, so this is exact to far below the counting noise).
template <class LogPdf>
double bin_integral(LogPdf log_pdf, double lower, double upper) {
    return boost::math::quadrature::gauss<double, 8>::integrate([&](double f) { return std::exp(log_pdf(f)); }, lower, upper);
}

inline std::vector<double> bin_counts(const std::vector<histogram_bin>& bins, std::size_t first, std::size_t last) {
    std::vector<double> counts;
    for (std::size_t k = first; k < last; ++k) counts.push_back(static_cast<double>(bins[k].count));
    return counts;
}

/// Five-point Gauss–Legendre nodes and weights on [−1, 1].
inline const double (&legendre5_nodes())[5] {
    static const double nodes[5] = {-0.9061798459386640, -0.5384693101056831, 0.0, 0.5384693101056831, 0.9061798459386640};
    return nodes;
}
inline const double (&legendre5_weights())[5] {
    static const double weights[5] = {0.2369268850561891, 0.4786286704993665, 0.5688888888888889, 0.4786286704993665,
                                      0.2369268850561891};
    return weights;
}

/// Eq. 11's six free parameters, θ = (ln A1, μ, ln σ, ln A2, ln(−B2), θ_deg), into a model.
inline two_regime_force<double> two_regime_from_internal(const Eigen::VectorXd& theta, double u_break) {
    return two_regime_force<double>(std::exp(theta[0]), theta[1], std::exp(theta[2]), std::exp(theta[3]),
                                    -std::exp(theta[4]), theta[5], u_break);
}

inline Eigen::VectorXd two_regime_natural(const Eigen::VectorXd& theta) {
    Eigen::VectorXd out(6);
    out << std::exp(theta[0]), theta[1], std::exp(theta[2]), std::exp(theta[3]), -std::exp(theta[4]), theta[5];
    return out;
}

}  // namespace detail

/// Fits Eq. 1, g(f) = (f+a)^b e^{−cf−d}, to the whole histogram.
///
/// The bins' expected counts N ∫_bin g are matched to the observed counts with
/// Poisson variances; the iteration runs in the parametrisation (mode, ln width,
/// ln skewness, ln peak) of detail::power_exponential_log_pdf, which keeps ln g
/// finite and the normal matrix well conditioned. d is free, so the fitted g has
/// mass ≈ 1 over the histogram's range.
/// \param histogram from make_force_histogram, with at least 5 bins
/// \throws fit_failed when the fit does not converge or ends at a < 0 (outside Eq. 1's domain)
/// \throws invalid_parameter on an unusable histogram or initial guess
inline force_fit_result<power_exponential_force<double>> fit_power_exponential(
    const force_histogram& histogram, const power_exponential_fit_options& options = {}) {
    const char* context = "fit_power_exponential";
    detail::require_count(context, "histogram.bins", histogram.bins.size(), 5);
    // Ten samples per parameter: fewer cannot pin down a skewness, the weakest of the four.
    detail::require_count(context, "histogram samples", histogram.sample_count(), 40);
    const power_exponential_force<double> start =
        options.initial_guess ? *options.initial_guess : detail::power_exponential_from_moments(histogram.samples);
    const Eigen::VectorXd initial = detail::power_exponential_internal(start);
    const std::vector<double> counts = detail::bin_counts(histogram.bins, 0, histogram.bins.size());
    const double n = static_cast<double>(histogram.sample_count());
    auto expected = [&](const Eigen::VectorXd& theta, Eigen::VectorXd& mu) {
        mu.resize(static_cast<Eigen::Index>(histogram.bins.size()));
        // a ≥ 0 is Eq. 1's domain: ln g must stay finite down to f = 0.
        const Eigen::VectorXd natural = detail::power_exponential_natural(theta);
        if (!natural.allFinite() || !(natural[0] >= 0)) { mu.setConstant(std::numeric_limits<double>::quiet_NaN()); return; }
        const std::size_t last = histogram.bins.size() - 1;
        for (std::size_t k = 0; k < last; ++k)
            mu[static_cast<Eigen::Index>(k)] = n * detail::bin_integral(
                [&](double f) { return detail::power_exponential_log_pdf(theta, f); }, histogram.bins[k].lower, histogram.bins[k].upper);
        // The top bin ends at the largest sample, so it always holds that sample: fitted as
        // [lower, ∞) it carries no bias from that data-chosen edge.
        try {
            mu[static_cast<Eigen::Index>(last)] =
                n * power_exponential_force<double>(natural[0], natural[1], natural[2], natural[3]).survival(histogram.bins[last].lower);
        } catch (const std::exception&) {
            // Γ(b+1, z) gives up for b in the millions, the Gaussian limit: reject the step.
            mu.setConstant(std::numeric_limits<double>::quiet_NaN());
        }
    };
    const detail::poisson_fit_outcome outcome = [&] {
        try {
            return detail::fit_poisson_counts(counts, expected, initial, options, context, true);
        } catch (const fit_failed& failure) {
            // The common cause deserves naming: Eq. 1 has no interior optimum for such data.
            throw fit_failed(failure.status(), std::string(failure.what()) +
                                                   "; Eq. 1 fails this way when the sample is barely right-skewed (its best"
                                                   " fit is then the Gaussian limit b -> infinity) or needs a < 0");
        }
    }();
    const Eigen::VectorXd natural = detail::power_exponential_natural(outcome.least_squares.parameters);
    if (!(natural[0] >= 0))
        throw fit_failed(fit_status::stalled, std::string("crushprob: ") + context + ": fitted a = " +
                                                  detail::format_value(natural[0]) + " is outside Eq. 1's domain a >= 0");
    const Eigen::MatrixXd covariance = detail::propagate_covariance(
        detail::power_exponential_natural, outcome.least_squares.parameters, outcome.least_squares.covariance);
    return {power_exponential_force<double>(natural[0], natural[1], natural[2], natural[3]),
            detail::name_parameters({"a", "b", "c", "d"}, natural, covariance), covariance, outcome.goodness,
            outcome.least_squares, outcome.passes};
}

/// Fits Eq. 2, g(f) = α e^{−βf}, to the bins that lie wholly above f0.
///
/// α is the density relative to all N samples (as in the paper), so the fitted
/// tail is continuous with the histogram's body. The returned model has
/// f_min = f0. The iteration runs in (ln α, β).
/// \param histogram from make_force_histogram
/// \param f0 start of the tail (normalised force), ≥ 0 and below the largest sample, with
///        at least 3 bins lying wholly above it
/// \throws invalid_parameter naming f0 when it is outside the data or leaves too few bins
/// \throws fit_failed when the fit does not converge
inline force_fit_result<exponential_tail_force<double>> fit_exponential_tail(
    const force_histogram& histogram, double f0, const exponential_tail_fit_options& options = {}) {
    const char* context = "fit_exponential_tail";
    detail::require_non_negative(context, "f0", f0);
    if (histogram.bins.empty()) detail::throw_invalid(context, "histogram.bins", "must not be empty", "0");
    if (!(f0 < histogram.edges.back()))
        detail::throw_invalid(context, "f0", "must lie below the largest sample f_max = " +
                              detail::format_value(histogram.edges.back()), detail::format_value(f0));
    // Bins straddling f0 are left out: part of their content belongs to the body.
    std::size_t first = 0;
    while (first < histogram.bins.size() && histogram.bins[first].lower < f0 * (1 - 1e-12)) ++first;
    const std::size_t used = histogram.bins.size() - first;
    if (used < 3)
        detail::throw_invalid(context, "f0", "must leave at least 3 bins wholly above it (it leaves " +
                              std::to_string(used) + ")", detail::format_value(f0));
    const double n = static_cast<double>(histogram.sample_count());
    const double tail_lower = histogram.bins[first].lower;
    double excess = 0;
    std::size_t tail_count = 0;
    for (double f : histogram.samples)
        if (f >= tail_lower) { excess += f - tail_lower; ++tail_count; }
    if (tail_count < 10 || !(excess > 0))
        detail::throw_invalid(context, "f0", "must leave at least 10 samples above it (it leaves " +
                              std::to_string(tail_count) + ")", detail::format_value(f0));
    Eigen::VectorXd initial(2);
    if (options.initial_guess) {
        initial << std::log(options.initial_guess->alpha()), options.initial_guess->beta();
    } else {
        const double beta = static_cast<double>(tail_count) / excess;
        initial << std::log(static_cast<double>(tail_count) / n * beta) + beta * tail_lower, beta;
    }
    const std::vector<double> counts = detail::bin_counts(histogram.bins, first, histogram.bins.size());
    auto expected = [&](const Eigen::VectorXd& theta, Eigen::VectorXd& mu) {
        mu.resize(static_cast<Eigen::Index>(used));
        const double beta = theta[1];
        if (!(beta > 0)) { mu.setConstant(std::numeric_limits<double>::quiet_NaN()); return; }
        for (std::size_t k = 0; k < used; ++k) {
            const histogram_bin& bin = histogram.bins[first + k];
            // N (α/β) e^{−β l} (1 − e^{−β w}), with expm1 for narrow bins; the top bin,
            // whose edge is the largest sample, is open: N (α/β) e^{−β l}.
            const double share = k + 1 == used ? 1.0 : -std::expm1(-beta * bin.width);
            mu[static_cast<Eigen::Index>(k)] = n * std::exp(theta[0] - std::log(beta) - beta * bin.lower) * share;
        }
    };
    const detail::poisson_fit_outcome outcome = detail::fit_poisson_counts(counts, expected, initial, options, context, false);
    auto natural = [](const Eigen::VectorXd& theta) {
        Eigen::VectorXd out(2);
        out << std::exp(theta[0]), theta[1];
        return out;
    };
    const Eigen::VectorXd values = natural(outcome.least_squares.parameters);
    const Eigen::MatrixXd covariance =
        detail::propagate_covariance(natural, outcome.least_squares.parameters, outcome.least_squares.covariance);
    return {exponential_tail_force<double>(values[0], values[1], f0),
            detail::name_parameters({"alpha", "beta"}, values, covariance), covariance, outcome.goodness,
            outcome.least_squares, outcome.passes};
}

/// Fits Eq. 11's G(f, I_R) (A1, μ, σ, A2, B2, θ; u_break fixed) to the joint (f, I_R) histogram.
///
/// A cell's expected count is N ∫_{ΔI} [S(f_lo | I) − S(f_hi | I)] dI with the model's closed-form
/// survival in f and 5-point Gauss–Legendre in I, split where the break line crosses the f edge
/// (the kink there would otherwise make χ² non-smooth and stall the fit). G is thus fitted as the
/// joint pdf of (f, I_R), which is the conditional g(f | I_R) when radii are uniform (docs/fitting.md). The iteration
/// runs in (ln A1, μ, ln σ, ln A2, ln(−B2), θ_deg), which keeps the constructor's signs.
/// \param histogram from make_force_radius_histogram, with more cells than 6
/// \throws fit_failed when the fit does not converge
/// \throws invalid_parameter on an unusable histogram, u_break or initial guess
inline force_fit_result<two_regime_force<double>> fit_two_regime(const force_radius_histogram& histogram,
                                                                 const two_regime_fit_options& options = {}) {
    const char* context = "fit_two_regime";
    detail::require_finite(context, "u_break", options.u_break);
    detail::require_count(context, "histogram.cells", histogram.cells.size(), 7);
    detail::require_count(context, "histogram samples", histogram.sample_count(), 60);  // ten per parameter
    const two_regime_force<double> start =
        options.initial_guess ? *options.initial_guess
                              : two_regime_force<double>(0.74, 0.40, 0.34, 20.3, -4.67, -41.6, options.u_break);
    if (start.A1() <= 0 || start.A2() <= 0)
        detail::throw_invalid(context, "initial_guess", "must have A1 > 0 and A2 > 0", detail::format_value(std::min(start.A1(), start.A2())));
    Eigen::VectorXd initial(6);
    initial << std::log(start.A1()), start.mu(), std::log(start.sigma()), std::log(start.A2()), std::log(-start.B2()),
        start.theta_deg();
    std::vector<double> counts;
    for (const auto& cell : histogram.cells) counts.push_back(static_cast<double>(cell.force_bin.count));
    const double n = static_cast<double>(histogram.sample_count());
    const std::size_t rows = histogram.rows(), columns = histogram.columns();
    std::vector<double> row_survival(histogram.force_edges.size());
    auto expected = [&](const Eigen::VectorXd& theta, Eigen::VectorXd& mu) {
        mu.setZero(static_cast<Eigen::Index>(counts.size()));
        if (!theta.allFinite() || !(std::abs(theta[5]) < 89.9)) { mu.setConstant(std::numeric_limits<double>::quiet_NaN()); return; }
        std::optional<two_regime_force<double>> trial;
        try {
            trial.emplace(detail::two_regime_from_internal(theta, options.u_break));
        } catch (const invalid_parameter&) {  // a trial step overflowed a parameter: reject it
            mu.setConstant(std::numeric_limits<double>::quiet_NaN());
            return;
        }
        const two_regime_force<double>& model = *trial;
        const double angle = theta[5] * boost::math::constants::pi<double>() / 180;
        const double cos_theta = std::cos(angle), sin_theta = std::sin(angle);
        auto integrate_index = [&](double x, double from, double to) {
            const double half = (to - from) / 2, middle = (to + from) / 2;
            double sum = 0;
            for (int q = 0; q < 5; ++q)
                sum += detail::legendre5_weights()[q] *
                       model.survival(x, std::clamp(middle + half * detail::legendre5_nodes()[q], 0.0, 1.0));
            return half * sum;
        };
        for (std::size_t row = 0; row < rows; ++row) {
            const double lower = histogram.index_edges[row], upper = histogram.index_edges[row + 1];
            for (std::size_t e = 0; e + 1 < row_survival.size(); ++e) {
                const double x = histogram.force_edges[e];
                // S(x | I) has a kink in I where the break line u = u_break crosses x (G jumps
                // there); splitting at it keeps the quadrature, and so χ²(θ), smooth in θ.
                const double crossing = sin_theta != 0 ? (options.u_break - x * cos_theta) / sin_theta : lower;
                row_survival[e] = crossing > lower && crossing < upper
                                      ? integrate_index(x, lower, crossing) + integrate_index(x, crossing, upper)
                                      : integrate_index(x, lower, upper);
            }
            // The top column, ending at the largest sample, is fitted as open: S(∞) = 0.
            row_survival.back() = 0;
            for (std::size_t column = 0; column < columns; ++column)
                mu[static_cast<Eigen::Index>(row * columns + column)] = n * (row_survival[column] - row_survival[column + 1]);
        }
    };
    const detail::poisson_fit_outcome outcome = detail::fit_poisson_counts(counts, expected, initial, options, context, true);
    const Eigen::VectorXd values = detail::two_regime_natural(outcome.least_squares.parameters);
    const Eigen::MatrixXd covariance = detail::propagate_covariance(
        detail::two_regime_natural, outcome.least_squares.parameters, outcome.least_squares.covariance);
    return {detail::two_regime_from_internal(outcome.least_squares.parameters, options.u_break),
            detail::name_parameters({"A1", "mu", "sigma", "A2", "B2", "theta_deg"}, values, covariance), covariance,
            outcome.goodness, outcome.least_squares, outcome.passes};
}

}  // namespace crushprob

#endif
