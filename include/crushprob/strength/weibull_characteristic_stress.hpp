#ifndef CRUSHPROB_STRENGTH_WEIBULL_CHARACTERISTIC_STRESS_HPP
#define CRUSHPROB_STRENGTH_WEIBULL_CHARACTERISTIC_STRESS_HPP

/// \file
/// Size-dependent strength: a Weibull characteristic stress σ = Φ/D² with the
/// size effect of its scale, so that h(Φ | R) is Weibull too.

#include <crushprob/core/error.hpp>
#include <crushprob/strength/dependence.hpp>
#include <crushprob/strength/detail/checks.hpp>
#include <crushprob/strength/detail/weibull_math.hpp>
#include <crushprob/core/working_precision.hpp>

#include <cmath>

namespace crushprob {

/// Φ = 4σR² (Eq. 14) with σ ~ Weibull(shape m, scale σ0 (R/R_ref)^{-3/m}):
/// the weakest-link size effect (scale ∝ volume^{-1/m} ∝ R^{-3/m}).
/// Given R, Φ is Weibull with shape m and scale 4σ0 R² (R/R_ref)^{-3/m} [N].
/// Every member takes the grain radius R [m], 0 < R < ∞, as its last argument.
template <class Real>
class weibull_characteristic_stress_strength {
public:
    /// The floating-point type of arguments and results.
    using real_type = Real;
    /// strength_dependence::conditional_on_radius: h(Φ | R), a Weibull distribution per radius R.
    static constexpr strength_dependence dependence = strength_dependence::conditional_on_radius;

    /// \param shape            m > 0
    /// \param sigma0           σ0 > 0 [Pa], the scale of σ at R = R_ref
    /// \param reference_radius R_ref > 0 [m]
    weibull_characteristic_stress_strength(Real shape, Real sigma0, Real reference_radius)
        : shape_(shape), sigma0_(sigma0), reference_radius_(reference_radius) {
        detail::require_positive(model, "shape", shape_);
        detail::require_positive(model, "sigma0", sigma0_);
        detail::require_positive(model, "reference_radius", reference_radius_);
    }

    /// The Weibull scale of Φ given R: 4σ0R²(R/R_ref)^{-3/m} [N].
    Real scale(const Real& radius) const {
        return Real(working_scale(radius));
    }
    /// h(Φ | R) [1/N].
    Real pdf(const Real& phi, const Real& radius) const {
        detail::require_strength_argument(model, phi);
        return Real(detail::weibull_pdf(W(shape_), working_scale(radius), W(phi)));
    }
    /// P(strength <= Φ | R).
    Real cdf(const Real& phi, const Real& radius) const {
        detail::require_strength_argument(model, phi);
        return Real(detail::weibull_cdf(W(shape_), working_scale(radius), W(phi)));
    }
    /// P(strength > Φ | R), computed directly.
    Real survival(const Real& phi, const Real& radius) const {
        detail::require_strength_argument(model, phi);
        return Real(detail::weibull_survival(W(shape_), working_scale(radius), W(phi)));
    }
    /// Φ with cdf(Φ, R) = p [N]. \param p in [0, 1]
    /// \param radius grain radius R [m], 0 < R < ∞
    /// \throws invalid_parameter naming 'p' when p is outside [0, 1] or NaN, or
    /// naming 'R' when radius is not positive and finite
    Real quantile(const Real& p, const Real& radius) const {
        detail::require_probability(model, p);
        return Real(detail::weibull_quantile(W(shape_), working_scale(radius), W(p)));
    }
    /// 0 N for every R.
    Real lower(const Real& radius) const {
        detail::require_radius_argument(model, radius);
        return Real(0);
    }
    /// +∞ for every R.
    Real upper(const Real& radius) const {
        detail::require_radius_argument(model, radius);
        return detail::infinity<Real>();
    }
    /// 1 for every R.
    Real mass(const Real& radius) const {
        detail::require_radius_argument(model, radius);
        return Real(1);
    }

    /// The shape m.
    Real shape() const { return shape_; }
    /// σ0 [Pa].
    Real sigma0() const { return sigma0_; }
    /// R_ref [m].
    Real reference_radius() const { return reference_radius_; }

private:
    static constexpr const char* model = "weibull_characteristic_stress_strength";

    using W = detail::working_precision_t<Real>;

    /// The scale kept in the working precision: its rounding would be
    /// amplified by (Φ/λ)^m in the tail like any other.
    W working_scale(const Real& radius) const {
        using std::pow;
        detail::require_radius_argument(model, radius);
        const W r(radius);
        return 4 * W(sigma0_) * r * r * pow(r / W(reference_radius_), -3 / W(shape_));
    }

    Real shape_;
    Real sigma0_;
    Real reference_radius_;
};

}  // namespace crushprob

#endif
