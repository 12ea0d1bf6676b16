#ifndef CRUSHPROB_FIT_DETAIL_POISSON_FIT_HPP
#define CRUSHPROB_FIT_DETAIL_POISSON_FIT_HPP

/// \file
/// Shared machinery of the histogram fits: weighted least squares of bin
/// counts with Poisson variances, reweighted until the variances are those of
/// the fitted model (which makes the estimate the Poisson maximum likelihood),
/// and the transfer of the covariance to the reported parameters.

#include <crushprob/fit/least_squares.hpp>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

namespace crushprob {

/// Which Poisson variance weights a bin's residual (n_i − μ_i)/σ_i.
enum class count_weighting {
    /// σ_i² = μ_i(θ) of the fitted model, by iterative reweighting: the fixed
    /// point solves the Poisson likelihood equations, unbiased even for bins
    /// with few or no counts.
    expected,
    /// σ_i² = max(n_i, 1), the observed counts (Neyman's χ²), one pass: biased
    /// low where counts are small, kept for comparison with classical fits.
    observed
};

/// Options common to the histogram fits of force_fits.hpp.
struct force_fit_options {
    /// Tolerances of each Levenberg–Marquardt pass.
    least_squares_options least_squares{};
    /// Variance model of the counts.
    count_weighting weighting = count_weighting::expected;
    /// Most reweighting passes before the fit is declared failed.
    std::size_t max_reweighting_passes = 40;  // each pass restarts from the last optimum, so passes are cheap
    /// Reweighting stops when no parameter moves by more than this many standard errors.
    double reweighting_tolerance = 1e-3;
    /// Set the samples at f = 0 exactly aside as a point mass and fit the density to the others
    /// (Eqs. 1 and 11; Eq. 2's tail never reaches f = 0). A DEM sample's grains without a contact
    /// ("rattlers", 14 % of the active grains of the kernel's paper-scale sample at 2 MPa) all sit
    /// at f = 0: no density can follow that spike, and fitted as density it drags Eq. 1 to a
    /// near-Gaussian with its mode at 0 and b → ∞, where the fit stalls. Such grains never
    /// crush, so the fitted model keeps mass 1 − (their fraction) and its S(x) for x > 0 stays
    /// that of every grain.
    bool separate_unloaded = true;
};

/// A fitted parameter in the model's own parametrisation.
struct fitted_parameter {
    /// The constructor argument's name ("a", "beta", "theta_deg", …).
    std::string name;
    /// Best-fit value, in the model's units (f is dimensionless; θ in degrees).
    double value = 0;
    /// Standard error, from the covariance propagated to this parametrisation (delta method).
    double standard_error = 0;
    /// Profile-likelihood interval [lower, upper] where the fit computes one (Eq. 1): the values
    /// at which χ² minimised over the other parameters rises by the chosen Δχ² (1: 68.3 %).
    /// Asymmetric where the parameter is a curved function of well-determined ones, as Eq. 1's
    /// a, b and d are; ±∞ where χ² never rises that far (e.g. b towards the Gaussian limit), a
    /// domain edge (a = 0) where the interval reaches it; NaN where not computed.
    double lower = std::numeric_limits<double>::quiet_NaN();
    double upper = std::numeric_limits<double>::quiet_NaN();
};

/// Pearson goodness of fit of a histogram fit: χ² = Σ (n_i − μ_i)²/μ_i over the fitted bins.
struct goodness_of_fit {
    /// Pearson χ².
    double chi_squared = 0;
    std::size_t degrees_of_freedom = 0;  ///< fitted bins − fitted parameters
    double reduced_chi_squared = 0;      ///< χ²/dof
    /// P(χ²_dof ≥ χ²) from boost::math::chi_squared; approximate where expected counts are below ~5.
    double p_value = 0;
    std::size_t bins = 0;                ///< bins (or cells) in the fit
};

namespace detail {

/// The outcome of fit_poisson_counts in the internal parametrisation.
struct poisson_fit_outcome {
    least_squares_result least_squares;
    goodness_of_fit goodness;
    std::size_t passes = 0;
};

/// Fits expected counts μ(θ) to observed counts n by weighted least squares.
/// \param expected callable `void(const Eigen::VectorXd& theta, Eigen::VectorXd& mu)`; non-finite μ
///        marks θ outside the model's domain.
/// \throws fit_failed when a pass does not converge or the reweighting does not settle
/// \param total_is_fixed true when the bins hold every sample (the top bin open), so Σ n_i = N is
///        fixed by design rather than Poisson: the covariance is then conditioned on Σ μ_i = N,
///        which removes the √N fluctuation of the total from amplitude-type parameters.
template <class Expected>
poisson_fit_outcome fit_poisson_counts(const std::vector<double>& counts, Expected expected, const Eigen::VectorXd& initial,
                                       const force_fit_options& options, const std::string& context,
                                       bool total_is_fixed) {
    const Eigen::Index m = static_cast<Eigen::Index>(counts.size());
    Eigen::VectorXd observed(m);
    for (Eigen::Index i = 0; i < m; ++i) observed[i] = counts[static_cast<std::size_t>(i)];
    // A quarter count floor keeps a bin the previous model thought empty from
    // dominating the next pass through a vanishing variance.
    const double variance_floor = 0.25;
    Eigen::VectorXd variance = observed.cwiseMax(1.0);
    Eigen::VectorXd mu(m);
    auto residuals = [&](const Eigen::VectorXd& theta, Eigen::VectorXd& r) {
        expected(theta, mu);
        r = (observed - mu).cwiseQuotient(variance.cwiseSqrt());
    };
    poisson_fit_outcome outcome;
    Eigen::VectorXd theta = initial;
    const std::size_t passes = options.weighting == count_weighting::expected ? std::max<std::size_t>(options.max_reweighting_passes, 1) : 1;
    bool settled = false;
    for (std::size_t pass = 0; pass < passes; ++pass) {
        least_squares_result result = fit_least_squares(residuals, theta, options.least_squares);
        result.require_converged(context + " (pass " + std::to_string(pass + 1) + ")");
        outcome.passes = pass + 1;
        const Eigen::VectorXd change = (result.parameters - theta).cwiseAbs();
        theta = result.parameters;
        outcome.least_squares = result;
        if (options.weighting == count_weighting::observed) { settled = true; break; }
        bool small = pass > 0;
        for (Eigen::Index j = 0; j < theta.size(); ++j)
            if (!(change[j] <= options.reweighting_tolerance * result.standard_errors[j])) small = false;
        expected(theta, mu);
        variance = mu.cwiseMax(variance_floor);
        if (small) { settled = true; break; }
    }
    if (!settled)
        throw fit_failed(fit_status::iteration_limit,
                         "crushprob: " + context + ": fit failed: Poisson reweighting did not settle in " +
                             std::to_string(passes) + " passes");
    if (total_is_fixed) {
        // Gaussian conditioning of θ̂ on the total: C − (Cg)(Cg)ᵀ/(gᵀCg), g = ∇_θ Σ μ_i.
        const Eigen::Index n = theta.size();
        Eigen::VectorXd total_gradient(n);
        for (Eigen::Index j = 0; j < n; ++j) {
            const double h = 1e-6 * std::max(std::abs(theta[j]), 1.0);
            Eigen::VectorXd shifted = theta;
            shifted[j] = theta[j] + h;
            expected(shifted, mu);
            const double up = mu.sum();
            shifted[j] = theta[j] - h;
            expected(shifted, mu);
            total_gradient[j] = (up - mu.sum()) / (2 * h);
        }
        Eigen::MatrixXd& covariance = outcome.least_squares.covariance;
        const Eigen::VectorXd projected = covariance * total_gradient;
        const double total_variance = total_gradient.dot(projected);
        if (total_gradient.allFinite() && total_variance > 0) {
            covariance -= projected * projected.transpose() / total_variance;
            outcome.least_squares.standard_errors = covariance.diagonal().cwiseMax(0.0).cwiseSqrt();
        }
    }
    expected(theta, mu);
    double chi2 = 0;
    for (Eigen::Index i = 0; i < m; ++i) {
        if (mu[i] > 0) chi2 += (observed[i] - mu[i]) * (observed[i] - mu[i]) / mu[i];
        else if (observed[i] > 0) chi2 = std::numeric_limits<double>::infinity();
    }
    outcome.goodness.chi_squared = chi2;
    outcome.goodness.bins = static_cast<std::size_t>(m);
    outcome.goodness.degrees_of_freedom = m > theta.size() ? static_cast<std::size_t>(m - theta.size()) : 0;
    outcome.goodness.reduced_chi_squared = outcome.goodness.degrees_of_freedom > 0
        ? chi2 / static_cast<double>(outcome.goodness.degrees_of_freedom) : std::numeric_limits<double>::quiet_NaN();
    outcome.goodness.p_value = chi_squared_p_value(chi2, outcome.goodness.degrees_of_freedom);
    return outcome;
}

/// Covariance of natural(θ) by the delta method, T C Tᵀ with T = ∂natural/∂θ by central differences.
template <class Natural>
Eigen::MatrixXd propagate_covariance(Natural natural, const Eigen::VectorXd& theta, const Eigen::MatrixXd& covariance) {
    const Eigen::VectorXd centre = natural(theta);
    Eigen::MatrixXd transfer(centre.size(), theta.size());
    for (Eigen::Index j = 0; j < theta.size(); ++j) {
        const double h = 1e-6 * std::max(std::abs(theta[j]), 1.0);
        Eigen::VectorXd up = theta, down = theta;
        up[j] += h;
        down[j] -= h;
        transfer.col(j) = (natural(up) - natural(down)) / (2 * h);
    }
    return transfer * covariance * transfer.transpose();
}

inline std::vector<fitted_parameter> name_parameters(const std::vector<std::string>& names, const Eigen::VectorXd& values,
                                                     const Eigen::MatrixXd& covariance) {
    std::vector<fitted_parameter> out;
    for (std::size_t j = 0; j < names.size(); ++j) {
        const auto k = static_cast<Eigen::Index>(j);
        fitted_parameter p;
        p.name = names[j];
        p.value = values[k];
        p.standard_error = std::sqrt(std::max(covariance(k, k), 0.0));
        out.push_back(p);
    }
    return out;
}

}  // namespace detail
}  // namespace crushprob

#endif
