#ifndef CRUSHPROB_STRENGTH_CALLABLE_HPP
#define CRUSHPROB_STRENGTH_CALLABLE_HPP

/// \file
/// A size-independent strength model made of user callables.

#include <crushprob/core/error.hpp>
#include <crushprob/strength/dependence.hpp>
#include <crushprob/strength/detail/checks.hpp>

#include <boost/math/special_functions/fpclassify.hpp>
#include <boost/math/tools/precision.hpp>
#include <boost/math/tools/toms748_solve.hpp>

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <type_traits>
#include <utility>

namespace crushprob {
namespace detail {
/// Marks a callable_strength built without a survival callable.
struct no_survival {};
}  // namespace detail

/// Strength pdf h(Φ) given by callables on [lower, upper] (upper may be +∞).
///
/// The callables are invoked with a Real Φ [N] inside the support only, and
/// their results converted to Real:
/// - pdf(Φ): h(Φ) [1/N];
/// - cdf(Φ): ∫_lower^Φ h; it must accept Φ = upper (also when upper = +∞),
///   because mass() = cdf(upper) is taken once, in the constructor;
/// - survival(Φ) (optional): ∫_Φ^upper h. Without it survival() is
///   mass() - cdf(Φ), whose absolute error is about ε·mass(): its relative
///   accuracy is lost where the survival falls towards ε, so supply a
///   survival callable when the upper tail matters.
/// quantile(p) inverts the normalised cdf by TOMS 748 bracketing (on the
/// survival for p > 1/2 when one is supplied, to keep the upper tail).
template <class Real, class Pdf, class Cdf, class Survival = detail::no_survival>
class callable_strength {
public:
    /// The floating-point type of arguments and results.
    using real_type = Real;
    /// strength_dependence::none: h(Φ) is the same for every grain size.
    static constexpr strength_dependence dependence = strength_dependence::none;
    /// Whether survival() calls a user callable (true) or is mass() - cdf (false).
    static constexpr bool has_survival = !std::is_same<Survival, detail::no_survival>::value;

    /// \param pdf callable h(Φ) [1/N] of the strength Φ [N], called on [lower, upper] only
    /// \param cdf callable ∫_lower^Φ h, called on (lower, upper) and once at upper
    /// \param survival callable ∫_Φ^upper h, called on (lower, upper) only
    /// \param lower finite, >= 0 [N]
    /// \param upper > lower [N], may be +∞
    /// \throws invalid_parameter on bad bounds, or naming 'cdf' when cdf(upper)
    ///         is not a positive finite mass
    callable_strength(Pdf pdf, Cdf cdf, Survival survival, Real lower, Real upper)
        : pdf_(std::move(pdf)), cdf_(std::move(cdf)), survival_(std::move(survival)),
          lower_(lower), upper_(upper) {
        detail::require_non_negative(model, "lower", lower_);
        detail::require_not_nan(model, "upper", upper_);
        if (!(upper_ > lower_))
            detail::throw_invalid(model, "upper",
                                  "must exceed 'lower' = " + detail::format_value(lower_),
                                  detail::format_value(upper_));
        mass_ = Real(cdf_(upper_));
        if (!(mass_ > 0) || !(boost::math::isfinite)(mass_))
            detail::throw_invalid(model, "cdf", "must give a positive finite mass cdf(upper)",
                                  detail::format_value(mass_));
    }

    /// h(Φ) [1/N]; 0 outside [lower, upper] without calling pdf.
    Real pdf(const Real& phi) const {
        detail::require_strength_argument(model, phi);
        if (phi < lower_ || phi > upper_) return Real(0);
        return Real(pdf_(phi));
    }
    /// ∫_lower^Φ h: 0 below lower, mass() above upper.
    Real cdf(const Real& phi) const {
        detail::require_strength_argument(model, phi);
        if (!(phi > lower_)) return Real(0);
        if (!(phi < upper_)) return mass_;
        return Real(cdf_(phi));
    }
    /// ∫_Φ^upper h: the survival callable, or mass() - cdf (see the class note).
    Real survival(const Real& phi) const {
        detail::require_strength_argument(model, phi);
        if (!(phi > lower_)) return mass_;
        if (!(phi < upper_)) return Real(0);
        return survival_inside(phi);
    }
    /// Φ with cdf(Φ)/mass() = p [N]; quantile(0) = lower, quantile(1) = upper.
    /// \param p in [0, 1]
    /// \throws computation_error when no bracket or no convergence is reached
    Real quantile(const Real& p) const {
        detail::require_probability(model, p);
        if (p == 0) return lower_;
        if (p == 1) return upper_;
        const bool from_top = has_survival && p > Real(0.5);
        const Real q = 1 - p;
        // Negative below the root, non-negative at and above it.
        auto residual = [&](const Real& phi) -> Real {
            if (!(phi > lower_)) return -p;
            if (!(phi < upper_)) return q;
            if (from_top) return q - survival_inside(phi) / mass_;
            return Real(cdf_(phi)) / mass_ - p;
        };
        Real lo = lower_;
        Real hi = upper_;
        if ((boost::math::isinf)(upper_)) {
            // Grow the bracket geometrically: the root may lie anywhere above lower.
            Real width = lower_ > 1 ? lower_ : Real(1);
            hi = lower_ + width;
            int doublings = 0;
            while (residual(hi) < 0) {
                if (++doublings > max_doublings || !(boost::math::isfinite)(hi))
                    throw computation_error(std::string("crushprob: ") + model +
                                            ": no finite bracket for quantile(p), p = " +
                                            detail::format_value(p));
                width *= 2;
                hi = lower_ + width;
            }
        }
        Real f_lo = -p;
        if (lo == 0) {
            // From lower = 0 the root may lie many decades below hi (a Weibull has
            // Φ ∝ p^{1/m}: 1e-78 N at p = 6e-276, m = 3.5), and TOMS 748 on [0, hi]
            // spends hundreds of iterations halving towards it. Shrink the bracket
            // by factors of 2^10 first, which costs one cdf call per factor.
            const Real step = 1024;
            while (hi > boost::math::tools::min_value<Real>() * step) {
                const Real below = hi / step;
                const Real f_below = residual(below);
                if (f_below < 0) {
                    lo = below;
                    f_lo = f_below;
                    break;
                }
                hi = below;
            }
        }
        const Real f_hi = residual(hi);
        std::uintmax_t iterations = max_iterations;
        // (Non-const: Boost 1.74's eps_tolerance::operator() is not const.)
        boost::math::tools::eps_tolerance<Real> relative(std::numeric_limits<Real>::digits - 3);
        // A root that underflows (lower = 0 and a tiny p: Weibull(0.5) gives Φ ≈ λp²)
        // can never meet a relative tolerance; a bracket narrower than the smallest
        // normal Real has found it as well as Real can say.
        const auto converged = [&relative](const Real& a, const Real& b) {
            using std::abs;
            return relative(a, b) || abs(b - a) <= boost::math::tools::min_value<Real>();
        };
        const auto bracket = boost::math::tools::toms748_solve(residual, lo, hi, f_lo, f_hi, converged, iterations);
        if (iterations >= max_iterations)
            throw computation_error(std::string("crushprob: ") + model +
                                    ": quantile(p) did not converge, p = " +
                                    detail::format_value(p));
        return (bracket.first + bracket.second) / 2;
    }

    /// The lower end of the support [N].
    Real lower() const { return lower_; }
    /// The upper end of the support [N], possibly +∞.
    Real upper() const { return upper_; }
    /// cdf(upper).
    Real mass() const { return mass_; }

private:
    static constexpr const char* model = "callable_strength";
    static constexpr int max_doublings = 4096;
    static constexpr std::uintmax_t max_iterations = 500;

    Real survival_inside(const Real& phi) const {
        if constexpr (has_survival)
            return Real(survival_(phi));
        else
            return mass_ - Real(cdf_(phi));
    }

    Pdf pdf_;
    Cdf cdf_;
    Survival survival_;
    Real lower_;
    Real upper_;
    Real mass_ = 0;
};

/// A callable strength without a survival callable (survival = mass - cdf).
/// \param pdf callable h(Φ) [1/N] of the strength Φ [N], called on [lower, upper] only
/// \param cdf callable ∫_lower^Φ h, called on (lower, upper) and once at upper
/// \throws invalid_parameter as the callable_strength constructor does
/// \param lower finite, >= 0 [N] \param upper > lower [N], may be +∞
template <class Real, class Pdf, class Cdf>
callable_strength<Real, Pdf, Cdf> make_callable_strength(Pdf pdf, Cdf cdf, Real lower,
                                                         Real upper) {
    return callable_strength<Real, Pdf, Cdf>(std::move(pdf), std::move(cdf),
                                             detail::no_survival{}, lower, upper);
}

/// A callable strength whose survival() calls survival(Φ) = ∫_Φ^upper h.
/// \param pdf callable h(Φ) [1/N] of the strength Φ [N], called on [lower, upper] only
/// \param cdf callable ∫_lower^Φ h, called on (lower, upper) and once at upper
/// \param survival callable ∫_Φ^upper h, called on (lower, upper) only
/// \throws invalid_parameter as the callable_strength constructor does
/// \param lower finite, >= 0 [N] \param upper > lower [N], may be +∞
template <class Real, class Pdf, class Cdf, class Survival>
callable_strength<Real, Pdf, Cdf, Survival> make_callable_strength(Pdf pdf, Cdf cdf,
                                                                   Survival survival,
                                                                   Real lower, Real upper) {
    return callable_strength<Real, Pdf, Cdf, Survival>(std::move(pdf), std::move(cdf),
                                                       std::move(survival), lower, upper);
}

}  // namespace crushprob

#endif
