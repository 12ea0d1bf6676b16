#ifndef CRUSHPROB_FIT_LEAST_SQUARES_HPP
#define CRUSHPROB_FIT_LEAST_SQUARES_HPP

/// \file
/// A small Levenberg–Marquardt engine for weighted nonlinear least squares,
/// built on Eigen's dense solvers (no GSL): the caller supplies weighted
/// residuals r_i(p) = (y_i − model_i(p)) / σ_i, the engine minimises
/// χ²(p) = Σ r_i² and returns the covariance (JᵀJ)⁻¹ = (J_mᵀ W J_m)⁻¹.

#include <crushprob/core/error.hpp>

#include <Eigen/Dense>

#include <boost/math/distributions/chi_squared.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <sstream>
#include <string>
#include <utility>

namespace crushprob {

/// How a least-squares fit ended. Only `converged` carries parameters.
enum class fit_status {
    converged,         ///< a convergence test passed at a point where the gradient vanishes
    iteration_limit,   ///< max_iterations reached before any convergence test passed
    stalled,           ///< no step reduces χ² although the gradient is not small (e.g. a domain boundary)
    non_finite_start,  ///< the residuals are not finite at the initial guess
    rank_deficient     ///< converged, but JᵀJ is singular: some parameter is not determined by the data
};

/// A readable name of a status, for messages.
inline const char* to_string(fit_status status) {
    switch (status) {
        case fit_status::converged: return "converged";
        case fit_status::iteration_limit: return "iteration limit reached";
        case fit_status::stalled: return "stalled (no step reduces chi-squared, gradient not small)";
        case fit_status::non_finite_start: return "residuals not finite at the initial guess";
        case fit_status::rank_deficient: return "rank-deficient Jacobian (parameters not determined)";
    }
    return "unknown";
}

/// Thrown by the fits of fit/ when a fit does not converge: a failed fit never
/// hands back its initial guess (or its last iterate) as if it were a result.
class fit_failed : public computation_error {
public:
    /// \param status how the fit ended (any status but converged)
    /// \param message the what() text, naming the fit and the reason
    fit_failed(fit_status status, const std::string& message) : computation_error(message), status_(status) {}
    /// Why the fit failed.
    fit_status status() const { return status_; }

private:
    fit_status status_;
};

/// Whether the covariance (JᵀWJ)⁻¹ is scaled by the reduced χ².
enum class covariance_scaling {
    none,                              ///< the σ_i are trusted as given (counting errors of a correct model)
    reduced_chi_squared,               ///< always scaled (σ_i known only up to a common factor)
    reduced_chi_squared_if_above_one   ///< scaled only when the model underfits (χ²/dof > 1): never shrinks errors
};

/// Tolerances and limits of the Levenberg–Marquardt iteration.
struct least_squares_options {
    /// Maximum number of Jacobian evaluations (outer iterations).
    std::size_t max_iterations = 200;
    /// Convergence when max_j |J_jᵀ r| / (‖J_j‖ ‖r‖) falls below this: the cosine of the angle
    /// between the residual vector and every Jacobian column (MINPACK's gtol), scale-free.
    double gradient_tolerance = 1e-8;
    /// Convergence when every accepted step satisfies |δ_j| ≤ step_tolerance (|p_j| + step_tolerance).
    double step_tolerance = 1e-10;
    /// Convergence when an accepted step lowers χ² by less than this fraction of χ².
    double chi_squared_tolerance = 1e-12;
    /// A step/χ² convergence counts only if the gradient cosine is below this too;
    /// otherwise the iteration has stalled (it is stuck, not at a minimum).
    double stall_gradient_tolerance = 1e-4;
    /// Initial damping λ, relative to the diagonal of JᵀJ.
    double initial_damping = 1e-3;
    /// Covariance scaling of the result.
    covariance_scaling scaling = covariance_scaling::reduced_chi_squared_if_above_one;
};

/// The outcome of a least-squares fit. `parameters`, `covariance` and
/// `standard_errors` are filled only when `converged()`; otherwise they are
/// empty and `last_iterate` says where the iteration stopped (not a result).
struct least_squares_result {
    /// How the iteration ended.
    fit_status status = fit_status::iteration_limit;
    /// Human-readable summary of the status, iterations and χ².
    std::string message;
    /// Best-fit parameters (empty unless converged).
    Eigen::VectorXd parameters;
    /// Covariance of the parameters, scaled per least_squares_options::scaling (empty unless converged).
    Eigen::MatrixXd covariance;
    /// √diag(covariance) (empty unless converged).
    Eigen::VectorXd standard_errors;
    /// Where the iteration stopped; for diagnosing failures only.
    Eigen::VectorXd last_iterate;
    /// χ² = Σ r_i² at last_iterate.
    double chi_squared = std::numeric_limits<double>::quiet_NaN();
    /// Number of residuals m.
    std::size_t residual_count = 0;
    /// m − n (0 when m ≤ n).
    std::size_t degrees_of_freedom = 0;
    /// χ²/dof (NaN when dof = 0).
    double reduced_chi_squared = std::numeric_limits<double>::quiet_NaN();
    /// P(χ²_dof ≥ χ²), the probability of a worse fit by chance (NaN when dof = 0).
    double p_value = std::numeric_limits<double>::quiet_NaN();
    /// Outer iterations (Jacobian evaluations) used.
    std::size_t iterations = 0;
    /// Residual evaluations used, including those of finite-difference Jacobians.
    std::size_t evaluations = 0;

    /// True when status is converged, the only case with parameters and covariance.
    bool converged() const { return status == fit_status::converged; }
    /// Throws fit_failed naming `context` unless converged.
    void require_converged(const std::string& context) const {
        if (!converged()) throw fit_failed(status, "crushprob: " + context + ": fit failed: " + message);
    }
};

/// Upper-tail probability of χ² with `dof` degrees of freedom; NaN when dof = 0.
inline double chi_squared_p_value(double chi_squared, std::size_t degrees_of_freedom) {
    if (degrees_of_freedom == 0 || !(chi_squared >= 0)) return std::numeric_limits<double>::quiet_NaN();
    if (chi_squared == std::numeric_limits<double>::infinity()) return 0;  // boost's cdf rejects an infinite argument
    const boost::math::chi_squared_distribution<double> distribution(static_cast<double>(degrees_of_freedom));
    return boost::math::cdf(boost::math::complement(distribution, chi_squared));
}

namespace detail {

inline bool all_finite(const Eigen::VectorXd& v) { return v.allFinite(); }

/// Largest cosine between the residual vector and a Jacobian column.
inline double gradient_cosine(const Eigen::MatrixXd& jacobian, const Eigen::VectorXd& residuals) {
    const double residual_norm = residuals.norm();
    if (residual_norm == 0) return 0;
    double worst = 0;
    for (Eigen::Index j = 0; j < jacobian.cols(); ++j) {
        const double column_norm = jacobian.col(j).norm();
        if (column_norm == 0) continue;
        worst = std::max(worst, std::abs(jacobian.col(j).dot(residuals)) / (column_norm * residual_norm));
    }
    return worst;
}

/// Central differences; a step whose residuals are not finite falls back to a
/// one-sided difference, so a parameter at a domain edge still gets a slope.
template <class Residuals>
bool central_difference_jacobian(Residuals& residuals, const Eigen::VectorXd& p, const Eigen::VectorXd& r0,
                                 Eigen::MatrixXd& jacobian, std::size_t& evaluations) {
    const double step_scale = std::cbrt(std::numeric_limits<double>::epsilon());
    const Eigen::Index n = p.size();
    jacobian.resize(r0.size(), n);
    Eigen::VectorXd forward(r0.size()), backward(r0.size());
    for (Eigen::Index j = 0; j < n; ++j) {
        const double h = step_scale * std::max(std::abs(p[j]), 1.0);
        Eigen::VectorXd shifted = p;
        shifted[j] = p[j] + h;
        residuals(shifted, forward);
        shifted[j] = p[j] - h;
        residuals(shifted, backward);
        evaluations += 2;
        const bool forward_ok = forward.size() == r0.size() && all_finite(forward);
        const bool backward_ok = backward.size() == r0.size() && all_finite(backward);
        if (forward_ok && backward_ok) jacobian.col(j) = (forward - backward) / (2 * h);
        else if (forward_ok) jacobian.col(j) = (forward - r0) / h;
        else if (backward_ok) jacobian.col(j) = (r0 - backward) / h;
        else return false;
    }
    return true;
}

}  // namespace detail

/// Minimises χ²(p) = Σ r_i(p)² by Levenberg–Marquardt with Marquardt's
/// diagonal scaling and Nielsen's damping update.
///
/// \param residuals callable `void(const Eigen::VectorXd& p, Eigen::VectorXd& r)` filling the
///        weighted residuals r_i = (y_i − model_i(p))/σ_i (dimensionless); a parameter vector
///        outside the model's domain is signalled by non-finite residuals, and the step is rejected.
/// \param jacobian callable `bool(const Eigen::VectorXd& p, const Eigen::VectorXd& r, Eigen::MatrixXd& J)`
///        filling J_ij = ∂r_i/∂p_j; returns false when it cannot.
/// \param initial starting parameters.
/// \param options tolerances, iteration limit, initial damping and covariance
/// scaling (least_squares_options); they are used as given, not validated.
/// \throws invalid_parameter naming 'initial' when it is empty, or 'residuals'
/// when they number fewer than the parameters. A fit that does not converge
/// does not throw: it returns its status (see least_squares_result::require_converged).
/// \return the result; parameters and covariance only when status is converged.
template <class Residuals, class Jacobian>
least_squares_result fit_least_squares(Residuals residuals, Jacobian jacobian, const Eigen::VectorXd& initial,
                                       const least_squares_options& options = {}) {
    least_squares_result result;
    const Eigen::Index n = initial.size();
    if (n == 0) detail::throw_invalid("fit_least_squares", "initial", "must hold at least one parameter", "0");
    Eigen::VectorXd p = initial;
    Eigen::VectorXd r;
    residuals(p, r);
    result.evaluations = 1;
    result.residual_count = static_cast<std::size_t>(r.size());
    result.degrees_of_freedom = r.size() > n ? static_cast<std::size_t>(r.size() - n) : 0;
    if (r.size() < n)
        detail::throw_invalid("fit_least_squares", "residuals", "must number at least the parameters (" +
                              std::to_string(n) + ")", std::to_string(r.size()));

    auto finish = [&](fit_status status, const std::string& why) {
        result.status = status;
        result.last_iterate = p;
        result.chi_squared = r.squaredNorm();
        if (result.degrees_of_freedom > 0) {
            result.reduced_chi_squared = result.chi_squared / static_cast<double>(result.degrees_of_freedom);
            result.p_value = chi_squared_p_value(result.chi_squared, result.degrees_of_freedom);
        }
        std::ostringstream text;
        text << to_string(status) << " (" << why << ") after " << result.iterations << " iterations, chi2 = "
             << result.chi_squared << " for " << result.degrees_of_freedom << " degrees of freedom";
        result.message = text.str();
        return result;
    };

    if (!detail::all_finite(r)) return finish(fit_status::non_finite_start, "initial residuals");

    double chi2 = r.squaredNorm();
    Eigen::MatrixXd J;
    double damping = -1;
    double damping_growth = 2;
    Eigen::VectorXd scale = Eigen::VectorXd::Zero(n);
    const char* reason = "";
    fit_status outcome = fit_status::iteration_limit;
    bool need_jacobian = true;
    Eigen::MatrixXd normal;
    Eigen::VectorXd gradient;

    while (result.iterations < options.max_iterations) {
        if (need_jacobian) {
            ++result.iterations;
            if (!jacobian(p, r, J) || !J.allFinite()) { outcome = fit_status::stalled; reason = "Jacobian not finite"; break; }
            normal = J.transpose() * J;
            gradient = J.transpose() * r;
            // Marquardt scaling with the running maximum of diag(JᵀJ), so a
            // parameter whose sensitivity briefly vanishes keeps a finite scale.
            scale = scale.cwiseMax(normal.diagonal());
            for (Eigen::Index j = 0; j < n; ++j)
                if (!(scale[j] > 0)) scale[j] = 1;
            if (damping < 0) damping = options.initial_damping;
            need_jacobian = false;
            if (detail::gradient_cosine(J, r) <= options.gradient_tolerance) {
                outcome = fit_status::converged; reason = "gradient below tolerance"; break;
            }
        }
        Eigen::MatrixXd damped = normal;
        damped.diagonal() += damping * scale;
        const Eigen::VectorXd step = damped.ldlt().solve(-gradient);
        if (!step.allFinite()) { damping *= damping_growth; damping_growth *= 2; continue; }
        const Eigen::VectorXd trial = p + step;
        Eigen::VectorXd trial_r;
        residuals(trial, trial_r);
        ++result.evaluations;
        const bool finite = trial_r.size() == r.size() && detail::all_finite(trial_r);
        const double trial_chi2 = finite ? trial_r.squaredNorm() : std::numeric_limits<double>::infinity();
        // Predicted decrease of the quadratic model: −2 δᵀg − δᵀ(JᵀJ)δ, always ≥ 0 here.
        const double predicted = -2 * step.dot(gradient) - step.dot(normal * step);
        const double actual = chi2 - trial_chi2;
        const bool small_step =
            ((step.array().abs()) <= options.step_tolerance * (p.array().abs() + options.step_tolerance)).all();
        if (finite && actual > 0) {
            const double rho = predicted > 0 ? actual / predicted : 1;
            p = trial;
            r = trial_r;
            const double previous = chi2;
            chi2 = trial_chi2;
            damping *= std::max(1.0 / 3.0, 1 - std::pow(2 * rho - 1, 3));
            damping_growth = 2;
            need_jacobian = true;
            if (small_step || actual <= options.chi_squared_tolerance * previous) {
                // Confirm at the new point that this is a minimum, not a crawl.
                ++result.iterations;
                if (!jacobian(p, r, J) || !J.allFinite()) { outcome = fit_status::stalled; reason = "Jacobian not finite"; break; }
                const double cosine = detail::gradient_cosine(J, r);
                if (cosine <= options.stall_gradient_tolerance) {
                    outcome = fit_status::converged;
                    reason = small_step ? "step below tolerance" : "chi2 change below tolerance";
                    break;
                }
                normal = J.transpose() * J;
                gradient = J.transpose() * r;
                scale = scale.cwiseMax(normal.diagonal());
                need_jacobian = false;
            }
        } else {
            if (small_step) {
                const double cosine = detail::gradient_cosine(J, r);
                if (cosine <= options.stall_gradient_tolerance) {
                    outcome = fit_status::converged; reason = "no smaller chi2 within step tolerance"; break;
                }
                outcome = fit_status::stalled; reason = "steps shrank to the tolerance without reducing chi2"; break;
            }
            damping *= damping_growth;
            damping_growth *= 2;
            if (!(damping < 1e30)) { outcome = fit_status::stalled; reason = "damping overflow"; break; }
        }
    }
    if (outcome == fit_status::iteration_limit) reason = "max_iterations";
    if (outcome != fit_status::converged) return finish(outcome, reason);

    // Covariance (JᵀJ)⁻¹ through the SVD of J: a singular value near zero means
    // a direction in parameter space the data do not constrain.
    if (need_jacobian) {
        ++result.iterations;
        if (!jacobian(p, r, J) || !J.allFinite()) return finish(fit_status::stalled, "Jacobian not finite at the minimum");
    }
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(J, Eigen::ComputeThinV);
    const Eigen::VectorXd singular = svd.singularValues();
    const double threshold = singular[0] * std::numeric_limits<double>::epsilon() * 1e3 *
                             static_cast<double>(std::max<Eigen::Index>(J.rows(), J.cols()));
    if (!(singular[0] > 0) || singular[singular.size() - 1] <= threshold)
        return finish(fit_status::rank_deficient, reason);
    const Eigen::VectorXd inverse_squares = singular.array().square().inverse();
    Eigen::MatrixXd covariance = svd.matrixV() * inverse_squares.asDiagonal() * svd.matrixV().transpose();
    result = finish(fit_status::converged, reason);
    const bool scale_by_chi2 =
        result.degrees_of_freedom > 0 &&
        (options.scaling == covariance_scaling::reduced_chi_squared ||
         (options.scaling == covariance_scaling::reduced_chi_squared_if_above_one && result.reduced_chi_squared > 1));
    if (scale_by_chi2) covariance *= result.reduced_chi_squared;
    result.parameters = p;
    result.covariance = covariance;
    result.standard_errors = covariance.diagonal().cwiseSqrt();
    return result;
}

/// fit_least_squares with a central-difference Jacobian (2n residual evaluations each).
template <class Residuals>
least_squares_result fit_least_squares(Residuals residuals, const Eigen::VectorXd& initial,
                                       const least_squares_options& options = {}) {
    std::size_t extra = 0;
    auto numeric = [&](const Eigen::VectorXd& p, const Eigen::VectorXd& r, Eigen::MatrixXd& J) {
        return detail::central_difference_jacobian(residuals, p, r, J, extra);
    };
    least_squares_result result = fit_least_squares(residuals, numeric, initial, options);
    result.evaluations += extra;
    return result;
}

}  // namespace crushprob

#endif
