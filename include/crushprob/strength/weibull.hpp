#ifndef CRUSHPROB_STRENGTH_WEIBULL_HPP
#define CRUSHPROB_STRENGTH_WEIBULL_HPP

/// \file
/// Weibull strength h(Φ) = (m/λ)(Φ/λ)^{m-1} e^{-(Φ/λ)^m} on [0, ∞), independent of size.

#include <crushprob/core/error.hpp>
#include <crushprob/strength/dependence.hpp>
#include <crushprob/strength/detail/checks.hpp>
#include <crushprob/strength/detail/weibull_math.hpp>
#include <crushprob/core/working_precision.hpp>

namespace crushprob {

/// Weibull strength distribution (shape m, scale λ [N]); mass 1, support [0, ∞).
template <class Real>
class weibull_strength {
public:
    /// The floating-point type of arguments and results.
    using real_type = Real;
    /// strength_dependence::none: h(Φ) is the same for every grain size.
    static constexpr strength_dependence dependence = strength_dependence::none;

    /// \param shape m > 0 (Weibull modulus)
    /// \param scale λ > 0 [N], the 63.2 % strength
    weibull_strength(Real shape, Real scale) : shape_(shape), scale_(scale) {
        detail::require_positive(model, "shape", shape_);
        detail::require_positive(model, "scale", scale_);
    }

    /// h(Φ) [1/N]; 0 for Φ < 0; +∞ at Φ = 0 when m < 1.
    Real pdf(const Real& phi) const {
        detail::require_strength_argument(model, phi);
        return Real(detail::weibull_pdf(W(shape_), W(scale_), W(phi)));
    }
    /// 1 - e^{-(Φ/λ)^m}.
    Real cdf(const Real& phi) const {
        detail::require_strength_argument(model, phi);
        return Real(detail::weibull_cdf(W(shape_), W(scale_), W(phi)));
    }
    /// e^{-(Φ/λ)^m}, computed directly: full relative accuracy deep in the tail.
    Real survival(const Real& phi) const {
        detail::require_strength_argument(model, phi);
        return Real(detail::weibull_survival(W(shape_), W(scale_), W(phi)));
    }
    /// λ (-ln(1-p))^{1/m} [N]; quantile(1) = +∞. \param p in [0, 1]
    Real quantile(const Real& p) const {
        detail::require_probability(model, p);
        return Real(detail::weibull_quantile(W(shape_), W(scale_), W(p)));
    }

    /// 0 N.
    Real lower() const { return Real(0); }
    /// +∞.
    Real upper() const { return detail::infinity<Real>(); }
    /// Exactly 1.
    Real mass() const { return Real(1); }
    /// Already normalised: a copy.
    weibull_strength normalised() const { return *this; }
    /// The shape m.
    Real shape() const { return shape_; }
    /// The scale λ [N].
    Real scale() const { return scale_; }

private:
    static constexpr const char* model = "weibull_strength";
    using W = detail::working_precision_t<Real>;
    Real shape_;
    Real scale_;
};

}  // namespace crushprob

#endif
