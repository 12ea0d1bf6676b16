#ifndef CRUSHPROB_FORCE_EXPONENTIAL_TAIL_HPP
#define CRUSHPROB_FORCE_EXPONENTIAL_TAIL_HPP

/// \file
/// The exponential tail g(f) = α e^{-βf} of the paper's Eq. 2, valid for f ≥ f_min.

#include <crushprob/core/error.hpp>

#include <cmath>
#include <limits>

namespace crushprob {

/// Exponential tail of the max-force pdf, g(f) = α e^{-βf} (Eq. 2: α = 247,
/// β = 3.77, f_min = 2), a function of the normalised force f = F/F̄.
///
/// The form is a fit to the tail only: it is valid for f ≥ f_min, and every
/// member evaluates it as printed wherever it is asked; callers that compose it
/// (crush_probability) report when they evaluate it below f_min. Its mass is
/// the mass of the tail, ∫_{f_min}^∞ g = (α/β) e^{-β f_min}.
template <class Real>
class exponential_tail_force {
public:
    /// The floating-point type of arguments and results.
    using real_type = Real;
    /// False: g(f) does not depend on the grain size.
    static constexpr bool size_conditional = false;

    /// \param alpha prefactor α > 0 \param beta decay rate β > 0
    /// \param f_min lower bound of validity, finite, ≥ 0
    exponential_tail_force(Real alpha, Real beta, Real f_min)
        : alpha_(alpha), beta_(beta), f_min_(f_min) {
        detail::require_positive("exponential_tail_force", "alpha", alpha);
        detail::require_positive("exponential_tail_force", "beta", beta);
        detail::require_non_negative("exponential_tail_force", "f_min", f_min);
    }

    /// Prefactor α > 0 of g(f) = α e^{-βf} (the density at f = 0 of the form as printed).
    Real alpha() const { return alpha_; }
    /// Decay rate β > 0, per unit normalised force.
    Real beta() const { return beta_; }
    /// Smallest normalised force where the form is valid.
    Real domain_lower() const { return f_min_; }

    /// g(f) = α e^{-βf} at the normalised force f = F/F̄, evaluated as printed for
    /// any f (also below f_min and below 0); never throws.
    Real pdf(const Real& f) const {
        using std::exp;
        return alpha_ * exp(-beta_ * f);
    }
    /// ln g(f) = ln α − βf, for any f; never throws.
    Real log_pdf(const Real& f) const {
        using std::log;
        return log(alpha_) - beta_ * f;
    }
    /// ∫_x^∞ g = (α/β) e^{-βx}, through its logarithm: α/β alone may over- or
    /// underflow where the survival does not.
    Real survival(const Real& x) const {
        using std::exp;
        return exp(log_survival(x));
    }
    /// ln α − ln β − βx: the quotient α/β is never formed (α = 1e300, β = 1e-10
    /// would overflow it).
    Real log_survival(const Real& x) const {
        using std::log;
        return log(alpha_) - log(beta_) - beta_ * x;
    }
    /// g/S: constant β, the reason an exponential tail is memoryless.
    Real hazard(const Real&) const { return beta_; }

    /// Mass of the tail over its domain [f_min, ∞).
    Real mass() const { return survival(f_min_); }
    /// Mean of f over the domain [f_min, ∞): f_min + 1/β.
    Real mean() const { return f_min_ + 1 / beta_; }
    /// A copy whose mass over [f_min, ∞) is one (α = β e^{β f_min}).
    exponential_tail_force normalised() const {
        using std::exp;
        return exponential_tail_force(beta_ * exp(beta_ * f_min_), beta_, f_min_);
    }

private:
    Real alpha_, beta_, f_min_;
};

}  // namespace crushprob

#endif
