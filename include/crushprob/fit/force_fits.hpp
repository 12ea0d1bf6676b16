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
#include <crushprob/paper.hpp>

#include <Eigen/Dense>

#include <boost/math/constants/constants.hpp>
#include <boost/math/quadrature/gauss.hpp>
#include <boost/math/special_functions/gamma.hpp>
#include <boost/math/tools/roots.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>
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
    /// Samples at f = 0 exactly (grains without a contact) that the fit set aside as a point
    /// mass (Eqs. 1 and 11 with force_fit_options::separate_unloaded; 0 otherwise).
    std::size_t unloaded_count = 0;
    /// unloaded_count / N with its binomial standard error. The fitted model then has mass
    /// 1 − unloaded_fraction, so its S(x) for x > 0 is that of all N samples.
    fitted_parameter unloaded_fraction{"unloaded_fraction", 0, 0};

    /// The parameter called `name`. \throws invalid_parameter for an unknown name
    const fitted_parameter& parameter(const std::string& name) const {
        for (const auto& p : parameters)
            if (p.name == name) return p;
        detail::throw_invalid("force_fit_result", "name", "must name a fitted parameter", name);
    }
};

/// Options of fit_power_exponential.
struct power_exponential_fit_options : force_fit_options {
    /// Starting point; by default a shifted gamma matched to the loaded samples' mean, variance and skewness.
    std::optional<power_exponential_force<double>> initial_guess;
    /// Compute profile-likelihood intervals of a, b, c and d (fitted_parameter::lower, upper).
    /// Their Wald standard errors describe a, b and d poorly: these lie on a curved ridge, and at
    /// a few thousand samples b's estimate is skewed (from 23 to 190 for b = 53 at N = 3500).
    bool profile_intervals = true;
    /// Rise of χ² that bounds the profile intervals, before the same χ²/dof scaling as the
    /// covariance (least_squares.scaling): 1 gives 68.3 %, 4 gives 95.4 %, 9 gives 99.7 %.
    double profile_delta_chi_squared = 1;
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

/// Stores the count of unloaded samples set aside and their fraction with its binomial error.
template <class Model>
void record_unloaded(force_fit_result<Model>& result, std::size_t unloaded, double samples) {
    const double share = static_cast<double>(unloaded) / samples;
    result.unloaded_count = unloaded;
    result.unloaded_fraction.value = share;
    result.unloaded_fraction.standard_error = std::sqrt(share * (1 - share) / samples);
}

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

/// θ of Eq. 1 with natural parameter `which` (0 a, 1 b, 2 c, 3 d) set to exp(t) for b and c
/// (which must stay positive) or to t for a and d, and the three remaining internal
/// coordinates `rest`, chosen so that the map is explicit:
///   a: rest = (ln s, ln κ, ln K), m = s/κ − a;      b: rest = (m, ln s, ln K), ln κ = −ln(b)/2;
///   c: rest = (m, ln κ, ln K), ln s = −ln κ − ln c;  d: rest = (m, ln s, ln κ), ln K = b ln(s/κ) − c m − d.
inline Eigen::VectorXd power_exponential_pinned(int which, double t, const Eigen::VectorXd& rest) {
    Eigen::VectorXd theta(4);
    switch (which) {
        case 0: theta << std::exp(rest[0] - rest[1]) - t, rest[0], rest[1], rest[2]; break;
        case 1: theta << rest[0], rest[1], -t / 2, rest[2]; break;
        case 2: theta << rest[0], -rest[1] - t, rest[1], rest[2]; break;
        default: {
            const double kappa = std::exp(rest[2]), s = std::exp(rest[1]);
            theta << rest[0], rest[1], rest[2], std::log(s / kappa) / (kappa * kappa) - rest[0] / (kappa * s) - t;
        }
    }
    return theta;
}

/// The coordinates (t, rest) of power_exponential_pinned at θ.
inline std::pair<double, Eigen::VectorXd> power_exponential_unpinned(int which, const Eigen::VectorXd& theta) {
    const Eigen::VectorXd natural = power_exponential_natural(theta);
    Eigen::VectorXd rest(3);
    switch (which) {
        case 0: rest << theta[1], theta[2], theta[3]; return {natural[0], rest};
        case 1: rest << theta[0], theta[1], theta[3]; return {std::log(natural[1]), rest};
        case 2: rest << theta[0], theta[2], theta[3]; return {std::log(natural[2]), rest};
        default: rest << theta[0], theta[1], theta[2]; return {natural[3], rest};
    }
}

/// Profile-likelihood interval of Eq. 1's natural parameter `which`: the t on either side of
/// the optimum where min over the rest of χ²(θ(t, rest)) first exceeds χ²_min + delta,
/// bracketed by doubling steps from the Wald error and refined by TOMS 748. `chi2(θ)` is the
/// weighted χ² of the final pass (non-finite outside the domain). A side that cannot be
/// determined (a profile fit fails first) is NaN; one where χ² never rises enough is ±∞;
/// a at its edge 0 bounds a's lower side.
template <class ResidualsAt>
std::pair<double, double> power_exponential_profile(int which, ResidualsAt residuals_at, const Eigen::VectorXd& optimum,
                                                    const Eigen::MatrixXd& covariance, double delta, double wald_error,
                                                    const least_squares_options& options) {
    // Plain variables, not a structured binding: C++17 lambdas may not capture bindings.
    const std::pair<double, Eigen::VectorXd> unpinned = power_exponential_unpinned(which, optimum);
    const double t_hat = unpinned.first;
    const Eigen::VectorXd rest_hat = unpinned.second;
    // Along the profile the optimum moves, to first order, along C ∇t / (∇tᵀ C ∇t) per unit of t:
    // the start of each pinned fit, far better than the last one where the ridge curves.
    Eigen::VectorXd gradient(4);
    for (Eigen::Index j = 0; j < 4; ++j) {
        const double h = 1e-6 * std::max(std::abs(optimum[j]), 1.0);
        Eigen::VectorXd up = optimum, down = optimum;
        up[j] += h;
        down[j] -= h;
        gradient[j] = (power_exponential_unpinned(which, up).first - power_exponential_unpinned(which, down).first) / (2 * h);
    }
    const Eigen::VectorXd slope = covariance * gradient / gradient.dot(covariance * gradient);
    Eigen::VectorXd r;
    residuals_at(optimum, r);
    const double chi2_min = r.squaredNorm();
    const bool logarithmic = which == 1 || which == 2;
    const double value_hat = logarithmic ? std::exp(t_hat) : t_hat;
    double step = logarithmic ? wald_error / value_hat : wald_error;
    if (!(step > 0) || !std::isfinite(step)) step = 1e-3 * std::max(std::abs(t_hat), 1.0);
    struct failed_profile {};
    Eigen::VectorXd rest = rest_hat;
    // The rise of the profiled χ² above the optimum at t, less delta.
    auto excess = [&](double t) {
        auto pinned = [&](const Eigen::VectorXd& q, Eigen::VectorXd& out) { residuals_at(power_exponential_pinned(which, t, q), out); };
        // A stationary point where some direction is flat (rank-deficient, as towards the Gaussian
        // limit) is still a minimum over the rest: its χ² counts.
        auto usable = [](const least_squares_result& r) { return r.converged() || r.status == fit_status::rank_deficient; };
        // Two starts, the lower minimum wins: the linear prediction and the last point profiled
        // (where the ridge curves away from the prediction, one of them can land on a worse local minimum).
        least_squares_result fit = fit_least_squares(pinned, rest, options);
        if (slope.allFinite()) {
            const least_squares_result predicted =
                fit_least_squares(pinned, power_exponential_unpinned(which, optimum + slope * (t - t_hat)).second, options);
            if (usable(predicted) && (!usable(fit) || predicted.chi_squared < fit.chi_squared)) fit = predicted;
        }
        if (!usable(fit)) throw failed_profile{};
        rest = fit.last_iterate;
        return fit.chi_squared - chi2_min - delta;
    };
    auto side = [&](double direction) {
        rest = rest_hat;
        double inside = t_hat, outside = t_hat;
        try {
            for (int doubling = 0;; ++doubling) {
                outside = t_hat + direction * step * std::ldexp(1.0, doubling);
                // χ² still below the bound a factor e^30 away in b or c, or 2^30 Wald errors away:
                // unbounded at this level.
                if ((logarithmic && std::abs(outside - t_hat) > 30) || doubling > 30)
                    return direction * std::numeric_limits<double>::infinity();
                if (which == 0 && outside < 0) {  // a ≥ 0 is Eq. 1's domain: its edge may bound the interval
                    if (excess(0.0) < 0) return 0.0;
                    outside = 0;
                    break;
                }
                bool beyond = false;
                try {
                    beyond = excess(outside) > 0;
                } catch (const failed_profile&) {
                    // A pinned fit far out on the ridge can fail: close in on it by halving.
                    double failed = outside;
                    for (int halving = 0; halving < 12 && !beyond; ++halving) {
                        const double middle = (inside + failed) / 2;
                        try {
                            if (excess(middle) > 0) { outside = middle; beyond = true; }
                            else inside = middle;
                        } catch (const failed_profile&) {
                            failed = middle;
                        }
                    }
                    if (!beyond) throw;
                }
                if (beyond) break;
                inside = outside;
            }
            std::uintmax_t iterations = 60;
            const double tolerance = 1e-4 * step;
            const auto root = boost::math::tools::toms748_solve(excess, std::min(inside, outside), std::max(inside, outside),
                                                                [&](double lo, double hi) { return hi - lo <= tolerance; },
                                                                iterations);
            const double t = (root.first + root.second) / 2;
            return logarithmic ? std::exp(t) : t;
        } catch (const failed_profile&) {
            return std::numeric_limits<double>::quiet_NaN();
        }
    };
    const double lower = side(-1), upper = side(+1);
    // b and c were profiled in ln: an unbounded lower side is 0.
    if (logarithmic && std::isinf(lower)) return {0.0, upper};
    return {lower, upper};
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
/// \param options the Levenberg–Marquardt tolerances, count weighting and
/// reweighting of force_fit_options, the unloaded-sample split, an optional
/// initial guess and the profile-likelihood intervals (profile_intervals,
/// bounded by a rise of χ² of profile_delta_chi_squared)
/// \throws fit_failed when the fit does not converge or ends at a < 0 (outside Eq. 1's domain)
/// \throws invalid_parameter on an unusable histogram or initial guess
inline force_fit_result<power_exponential_force<double>> fit_power_exponential(
    const force_histogram& histogram, const power_exponential_fit_options& options = {}) {
    const char* context = "fit_power_exponential";
    detail::require_count(context, "histogram.bins", histogram.bins.size(), 5);
    // Unloaded grains (f = 0 exactly) are a point mass, not part of the density: set aside.
    std::vector<double> loaded;
    for (double f : histogram.samples)
        if (!options.separate_unloaded || f > 0) loaded.push_back(f);
    const std::size_t unloaded = histogram.sample_count() - loaded.size();
    // Ten samples per parameter: fewer cannot pin down a skewness, the weakest of the four.
    detail::require_count(context, options.separate_unloaded ? "histogram samples with f > 0" : "histogram samples",
                          loaded.size(), 40);
    const double n = static_cast<double>(histogram.sample_count());
    const double loaded_share = static_cast<double>(loaded.size()) / n;
    power_exponential_force<double> start = options.initial_guess ? *options.initial_guess
                                                                   : detail::power_exponential_from_moments(loaded);
    // The moment start has mass ≈ 1; the loaded grains hold only loaded_share of the N samples.
    if (!options.initial_guess && unloaded > 0)
        start = power_exponential_force<double>(start.a(), start.b(), start.c(), start.d() - std::log(loaded_share));
    const Eigen::VectorXd initial = detail::power_exponential_internal(start);
    std::vector<double> counts = detail::bin_counts(histogram.bins, 0, histogram.bins.size());
    counts.front() -= static_cast<double>(unloaded);  // f = 0 falls in the first bin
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
                                                   " fit is then the Gaussian limit b -> infinity) or needs a < 0" +
                                                   (!options.separate_unloaded && histogram.bins.front().count > 0 &&
                                                            std::count(histogram.samples.begin(), histogram.samples.end(), 0.0) > 0
                                                        ? ", or when grains at f = 0 (left in by separate_unloaded = false) make a spike"
                                                        : ""));
        }
    }();
    const Eigen::VectorXd natural = detail::power_exponential_natural(outcome.least_squares.parameters);
    if (!(natural[0] >= 0))
        throw fit_failed(fit_status::stalled, std::string("crushprob: ") + context + ": fitted a = " +
                                                  detail::format_value(natural[0]) + " is outside Eq. 1's domain a >= 0");
    Eigen::MatrixXd covariance = detail::propagate_covariance(
        detail::power_exponential_natural, outcome.least_squares.parameters, outcome.least_squares.covariance);
    // The fit is conditioned on the loaded count; that count is itself binomial, and d carries
    // its logarithm: var(ln(loaded share)) = p0 / (N (1 − p0)), independent of the shape.
    const double unloaded_share = static_cast<double>(unloaded) / n;
    covariance(3, 3) += unloaded_share / (n * loaded_share);
    force_fit_result<power_exponential_force<double>> result{
        power_exponential_force<double>(natural[0], natural[1], natural[2], natural[3]),
        detail::name_parameters({"a", "b", "c", "d"}, natural, covariance), covariance, outcome.goodness,
        outcome.least_squares, outcome.passes};
    detail::record_unloaded(result, unloaded, n);
    if (options.profile_intervals) {
        // The final pass's χ², its weights 1/μ̂ held fixed, profiled over the other parameters.
        const Eigen::VectorXd& optimum = outcome.least_squares.parameters;
        Eigen::VectorXd mu_hat;
        expected(optimum, mu_hat);
        const Eigen::VectorXd sigma = mu_hat.cwiseMax(0.25).cwiseSqrt();
        const Eigen::VectorXd observed = Eigen::Map<const Eigen::VectorXd>(counts.data(), static_cast<Eigen::Index>(counts.size()));
        Eigen::VectorXd mu_trial;
        auto residuals_at = [&](const Eigen::VectorXd& theta, Eigen::VectorXd& r) {
            expected(theta, mu_trial);
            r = (observed - mu_trial).cwiseQuotient(sigma);
        };
        const double reduced = outcome.least_squares.reduced_chi_squared;
        const covariance_scaling scaling = options.least_squares.scaling;
        const bool scaled = scaling == covariance_scaling::reduced_chi_squared ||
                            (scaling == covariance_scaling::reduced_chi_squared_if_above_one && reduced > 1);
        const double delta = options.profile_delta_chi_squared * (scaled ? reduced : 1.0);
        for (int which = 0; which < 4; ++which) {
            fitted_parameter& p = result.parameters[static_cast<std::size_t>(which)];
            std::tie(p.lower, p.upper) =
                detail::power_exponential_profile(which, residuals_at, optimum, outcome.least_squares.covariance, delta,
                                                  p.standard_error, options.least_squares);
        }
        // d also carries the binomial spread of ln(loaded share), independent of the shape.
        fitted_parameter& d = result.parameters[3];
        const double binomial = options.profile_delta_chi_squared * unloaded_share / (n * loaded_share);
        d.lower = d.value - std::sqrt((d.value - d.lower) * (d.value - d.lower) + binomial);
        d.upper = d.value + std::sqrt((d.upper - d.value) * (d.upper - d.value) + binomial);
    }
    return result;
}

/// Fits Eq. 2, g(f) = α e^{−βf}, to the bins that lie wholly above f0.
///
/// α is the density relative to all N samples (as in the paper), so the fitted
/// tail is continuous with the histogram's body. The returned model has
/// f_min = f0. The iteration runs in (ln α, β).
/// \param histogram from make_force_histogram
/// \param f0 start of the tail (normalised force), ≥ 0 and below the largest sample, with
///        at least 3 bins lying wholly above it
/// \param options the Levenberg–Marquardt tolerances, count weighting and
/// reweighting of force_fit_options and an optional initial guess
/// (separate_unloaded has no effect: the tail never reaches f = 0)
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
/// \param options the Levenberg–Marquardt tolerances, count weighting and
/// reweighting of force_fit_options, the unloaded-sample split, the fixed
/// u_break (finite) and an optional initial guess
/// \throws fit_failed when the fit does not converge
/// \throws invalid_parameter on an unusable histogram, u_break or initial guess
inline force_fit_result<two_regime_force<double>> fit_two_regime(const force_radius_histogram& histogram,
                                                                 const two_regime_fit_options& options = {}) {
    const char* context = "fit_two_regime";
    detail::require_finite(context, "u_break", options.u_break);
    detail::require_count(context, "histogram.cells", histogram.cells.size(), 7);
    const two_regime_force<double> printed = paper::eq11_force<double>();
    const two_regime_force<double> start =
        options.initial_guess ? *options.initial_guess
                              : two_regime_force<double>(printed.A1(), printed.mu(), printed.sigma(), printed.A2(), printed.B2(),
                                                         printed.theta_deg(), options.u_break);
    if (start.A1() <= 0 || start.A2() <= 0)
        detail::throw_invalid(context, "initial_guess", "must have A1 > 0 and A2 > 0", detail::format_value(std::min(start.A1(), start.A2())));
    Eigen::VectorXd initial(6);
    initial << std::log(start.A1()), start.mu(), std::log(start.sigma()), std::log(start.A2()), std::log(-start.B2()),
        start.theta_deg();
    std::vector<double> counts;
    for (const auto& cell : histogram.cells) counts.push_back(static_cast<double>(cell.force_bin.count));
    const double n = static_cast<double>(histogram.sample_count());
    const std::size_t rows = histogram.rows(), columns = histogram.columns();
    // Unloaded grains (f = 0 exactly) are a point mass in the first column of their row: set aside.
    std::size_t unloaded = 0;
    if (options.separate_unloaded)
        for (std::size_t i = 0; i < histogram.samples.size(); ++i)
            if (histogram.samples[i] == 0) {
                const std::size_t row = detail::bin_index(histogram.index_edges, histogram.radius_indices[i]);
                if (row < rows) { counts[row * columns] -= 1; ++unloaded; }
            }
    detail::require_count(context, options.separate_unloaded ? "histogram samples with f > 0" : "histogram samples",
                          histogram.sample_count() - unloaded, 60);  // ten per parameter
    const double loaded_share = static_cast<double>(histogram.sample_count() - unloaded) / n;
    if (!options.initial_guess) {  // the paper's amplitudes are for mass ≈ 1; the loaded grains hold loaded_share
        initial[0] += std::log(loaded_share);
        initial[3] += std::log(loaded_share);
    }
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
    // The fit is conditioned on the loaded count, itself binomial: ln A1 and ln A2 both carry
    // ln(loaded share), of variance p0 / (N (1 − p0)), independent of the shape.
    Eigen::MatrixXd internal = outcome.least_squares.covariance;
    const double unloaded_share = static_cast<double>(unloaded) / n;
    const double share_variance = unloaded_share / (n * loaded_share);
    for (Eigen::Index i : {0, 3})
        for (Eigen::Index j : {0, 3}) internal(i, j) += share_variance;
    const Eigen::MatrixXd covariance =
        detail::propagate_covariance(detail::two_regime_natural, outcome.least_squares.parameters, internal);
    force_fit_result<two_regime_force<double>> result{
        detail::two_regime_from_internal(outcome.least_squares.parameters, options.u_break),
        detail::name_parameters({"A1", "mu", "sigma", "A2", "B2", "theta_deg"}, values, covariance), covariance,
        outcome.goodness, outcome.least_squares, outcome.passes};
    detail::record_unloaded(result, unloaded, n);
    return result;
}

}  // namespace crushprob

#endif
