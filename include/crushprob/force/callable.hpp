#ifndef CRUSHPROB_FORCE_CALLABLE_HPP
#define CRUSHPROB_FORCE_CALLABLE_HPP

/// \file
/// Force models from user callables: the pdf is all a user supplies, and the
/// survival is its integral by exp–sinh quadrature.

#include <crushprob/core/error.hpp>
#include <crushprob/core/quadrature.hpp>

#include <boost/math/tools/precision.hpp>

#include <cmath>
#include <limits>
#include <utility>

namespace crushprob {

namespace detail {

template <class Real>
Real checked_density(const char* model, const Real& value, const Real& f) {
    if (!(value >= 0) || !(boost::math::isfinite)(value))
        throw computation_error(std::string("crushprob: ") + model + ": the user pdf returned " + format_value(value) +
                                " at f = " + format_value(f) + "; a pdf must be finite and non-negative");
    return value;
}

/// The survival's quadrature tolerance: tight enough that its error stays below
/// any tolerance a probability evaluation may request.
template <class Real>
Real callable_survival_tolerance() {
    return 16 * boost::math::tools::epsilon<Real>();
}

}  // namespace detail

/// g(f) from a callable `Real pdf(Real f)`, valid on f ≥ domain_lower.
/// The survival is ∫_x^∞ pdf by exp–sinh: the callable must be smooth on
/// (x, ∞) (split kinks into a custom model), and survivals below the smallest
/// normal Real underflow to zero (ln S = −∞) instead of being exact.
template <class Real, class Pdf>
class callable_force {
public:
    /// The floating-point type of arguments and results.
    using real_type = Real;
    /// False: g(f) does not depend on the grain size.
    static constexpr bool size_conditional = false;

    /// \param pdf callable `Real pdf(Real f)` of the normalised force f = F/F̄
    /// (dimensionless); it must return a finite, non-negative density for f ≥ 0
    /// \param domain_lower smallest f where the pdf is valid, finite, ≥ 0; it is
    /// reported (domain_lower()), not enforced
    /// \param scale factor > 0, finite, that multiplies every value of the pdf
    /// \throws invalid_parameter if domain_lower is negative or not finite, or
    /// scale is not positive and finite
    explicit callable_force(Pdf pdf, Real domain_lower = Real(0), Real scale = Real(1))
        : pdf_(std::move(pdf)), domain_lower_(domain_lower), scale_(scale) {
        detail::require_non_negative("callable_force", "domain_lower", domain_lower);
        detail::require_positive("callable_force", "scale", scale);
    }

    /// Smallest normalised force f where the pdf is valid, as given to the constructor.
    Real domain_lower() const { return domain_lower_; }
    /// g(f) = scale · pdf(f) for f ≥ 0 and 0 for f < 0; f is the normalised force F/F̄.
    /// \throws computation_error if the user pdf returns a negative, NaN or
    /// infinite value
    Real pdf(const Real& f) const {
        if (f < 0) return Real(0);
        return scale_ * detail::checked_density("callable_force", Real(pdf_(f)), f);
    }
    /// ln g(f); −∞ where g(f) = 0 (f < 0 included).
    /// \throws computation_error as pdf() does
    Real log_pdf(const Real& f) const {
        using std::log;
        return log(pdf(f));
    }
    /// S(x) = ∫_max(x,0)^∞ g(f) df by exp–sinh quadrature at relative tolerance
    /// 16 ε; x is a normalised force, any value (x < 0 integrates from 0).
    /// \throws computation_error as pdf() does, at any quadrature node
    Real survival(const Real& x) const {
        const Real from = x > 0 ? x : Real(0);
        return integrate_exp_sinh<Real>([&](const Real& f) { return pdf(f); }, from,
                                        detail::callable_survival_tolerance<Real>())
            .value;
    }
    /// ln S(x); −∞ where S(x) underflows to zero.
    /// \throws computation_error as survival() does
    Real log_survival(const Real& x) const {
        using std::log;
        return log(survival(x));
    }
    /// ∫_0^∞ g = S(0), which is one only for a normalised pdf.
    /// \throws computation_error as survival() does
    Real mass() const { return survival(Real(0)); }
    /// Mean normalised force ∫_0^∞ f g(f) df / mass() by exp–sinh quadrature.
    /// \throws computation_error as survival() does
    Real mean() const {
        return integrate_exp_sinh<Real>([&](const Real& f) { return f * pdf(f); }, Real(0),
                                        detail::callable_survival_tolerance<Real>())
                   .value / mass();
    }
    /// A copy whose scale is divided by mass(), so that its mass is one.
    /// \throws invalid_parameter if mass() is zero or not finite (the new scale is
    /// not positive and finite); computation_error as survival() does
    callable_force normalised() const { return callable_force(pdf_, domain_lower_, scale_ / mass()); }

private:
    Pdf pdf_;
    Real domain_lower_;
    Real scale_;
};

/// g(f | I_R) from a callable `Real pdf(Real f, Real radius_index)`.
template <class Real, class Pdf>
class callable_conditional_force {
public:
    /// The floating-point type of arguments and results.
    using real_type = Real;
    /// True: the pdf takes the radius index I_R as a trailing argument.
    static constexpr bool size_conditional = true;

    /// \param pdf callable `Real pdf(Real f, Real radius_index)` of the normalised
    /// force f = F/F̄ (dimensionless) and the radius index I_R ∈ [0, 1]; it must
    /// return a finite, non-negative density for f ≥ 0
    /// \param domain_lower smallest f where the pdf is valid, finite, ≥ 0; it is
    /// reported (domain_lower()), not enforced
    /// \throws invalid_parameter if domain_lower is negative or not finite
    explicit callable_conditional_force(Pdf pdf, Real domain_lower = Real(0))
        : pdf_(std::move(pdf)), domain_lower_(domain_lower) {
        detail::require_non_negative("callable_conditional_force", "domain_lower", domain_lower);
    }

    /// Smallest normalised force f where the pdf is valid, as given to the constructor.
    Real domain_lower() const { return domain_lower_; }
    /// g(f | I_R) = pdf(f, I_R) for f ≥ 0 and 0 for f < 0; f is the normalised
    /// force F/F̄, radius_index is I_R = (R − R_min)/(R_max − R_min) ∈ [0, 1].
    /// \throws invalid_parameter if radius_index is outside [0, 1] or NaN
    /// \throws computation_error if the user pdf returns a negative, NaN or
    /// infinite value
    Real pdf(const Real& f, const Real& radius_index) const {
        check_index(radius_index);
        if (f < 0) return Real(0);
        return detail::checked_density("callable_conditional_force", Real(pdf_(f, radius_index)), f);
    }
    /// ln g(f | I_R); −∞ where g = 0 (f < 0 included).
    /// \throws invalid_parameter, computation_error as pdf() does
    Real log_pdf(const Real& f, const Real& radius_index) const {
        using std::log;
        return log(pdf(f, radius_index));
    }
    /// S(x | I_R) = ∫_max(x,0)^∞ g(f | I_R) df by exp–sinh quadrature at relative
    /// tolerance 16 ε; x is a normalised force, radius_index I_R ∈ [0, 1].
    /// \throws invalid_parameter if radius_index is outside [0, 1] or NaN
    /// \throws computation_error as pdf() does, at any quadrature node
    Real survival(const Real& x, const Real& radius_index) const {
        check_index(radius_index);
        const Real from = x > 0 ? x : Real(0);
        return integrate_exp_sinh<Real>([&](const Real& f) { return pdf(f, radius_index); }, from,
                                        detail::callable_survival_tolerance<Real>())
            .value;
    }
    /// ln S(x | I_R); −∞ where S underflows to zero.
    /// \throws invalid_parameter, computation_error as survival() does
    Real log_survival(const Real& x, const Real& radius_index) const {
        using std::log;
        return log(survival(x, radius_index));
    }
    /// Conditional mass ∫_0^∞ g(f | I_R) df = S(0 | I_R) at radius index I_R ∈ [0, 1].
    /// \throws invalid_parameter, computation_error as survival() does
    Real mass(const Real& radius_index) const { return survival(Real(0), radius_index); }

private:
    static void check_index(const Real& radius_index) {
        if (!(radius_index >= 0 && radius_index <= 1))
            detail::throw_invalid("callable_conditional_force", "radius_index", "must lie in [0, 1]",
                                  detail::format_value(radius_index));
    }
    Pdf pdf_;
    Real domain_lower_;
};

/// A callable_force with scale one, deducing Pdf.
/// \param pdf callable `Real pdf(Real f)` of the normalised force f = F/F̄
/// \param domain_lower smallest f where the pdf is valid, finite, ≥ 0
/// \throws invalid_parameter if domain_lower is negative or not finite
template <class Real, class Pdf>
callable_force<Real, Pdf> make_callable_force(Pdf pdf, Real domain_lower = Real(0)) {
    return callable_force<Real, Pdf>(std::move(pdf), domain_lower);
}

/// A callable_conditional_force, deducing Pdf.
/// \param pdf callable `Real pdf(Real f, Real radius_index)`, f = F/F̄, I_R ∈ [0, 1]
/// \param domain_lower smallest f where the pdf is valid, finite, ≥ 0
/// \throws invalid_parameter if domain_lower is negative or not finite
template <class Real, class Pdf>
callable_conditional_force<Real, Pdf> make_callable_conditional_force(Pdf pdf, Real domain_lower = Real(0)) {
    return callable_conditional_force<Real, Pdf>(std::move(pdf), domain_lower);
}

}  // namespace crushprob

#endif
