#ifndef CRUSHPROB_STRENGTH_POWER_LAW_HPP
#define CRUSHPROB_STRENGTH_POWER_LAW_HPP

/// \file
/// Power-law strength pdf h(Φ) = k Φ^a on [Φmin, Φmax] (Eq. 3 of the paper:
/// k = 0.0395 N^{-1/2}, a = -1/2, 160..640 N).

#include <crushprob/core/error.hpp>
#include <crushprob/strength/dependence.hpp>
#include <crushprob/strength/detail/checks.hpp>

#include <boost/math/special_functions/expm1.hpp>
#include <boost/math/special_functions/log1p.hpp>

#include <cmath>
#include <limits>

namespace crushprob {

/// Strength pdf h(Φ) = k Φ^exponent on [min, max], Φ in N, independent of size.
///
/// The pdf is kept as given: its mass k ∫ Φ^a dΦ need not be 1 (Eq. 3 as
/// printed has mass 0.99928); mass() reports it and normalised() rescales k.
/// exponent = -1 is legal (the integrals become logarithms); for
/// exponent <= -1 the lower bound must be positive so that the mass is finite.
template <class Real>
class power_law_strength {
public:
    /// The floating-point type of arguments and results.
    using real_type = Real;
    /// strength_dependence::none: h(Φ) is the same for every grain size.
    static constexpr strength_dependence dependence = strength_dependence::none;

    /// \param k        prefactor [N^{-1-exponent}], positive and finite
    /// \param exponent a, finite (any sign; -1 allowed)
    /// \param min      Φmin [N]: >= 0 when exponent > -1, > 0 otherwise
    /// \param max      Φmax [N], finite, > min
    /// \throws invalid_parameter on a violation or when the mass over- or underflows Real
    power_law_strength(Real k, Real exponent, Real min, Real max)
        : k_(k), exponent_(exponent), min_(min), max_(max) {
        detail::require_positive(model, "k", k_);
        detail::require_finite(model, "exponent", exponent_);
        if (exponent_ > -1)
            detail::require_non_negative(model, "min", min_);
        else
            detail::require_positive(model, "min", min_);
        detail::require_ordered(model, "min", min_, "max", max_);
        mass_ = k_ * integral(min_, max_);
        if (!(mass_ > 0) || !(boost::math::isfinite)(mass_))
            detail::throw_invalid(model, "k", "must give a positive finite mass k*int(phi^exponent)",
                                  detail::format_value(k_) + " (mass " +
                                      detail::format_value(mass_) + ")");
    }

    /// h(Φ) [1/N]; 0 outside [min, max].
    Real pdf(const Real& phi) const {
        using std::pow;
        detail::require_strength_argument(model, phi);
        if (phi < min_ || phi > max_) return Real(0);
        if (phi == 0) {
            // pow(0, a < 0) is a pole; spelt out because not every Real's pow agrees.
            if (exponent_ == 0) return k_;
            return exponent_ > 0 ? Real(0) : std::numeric_limits<Real>::infinity();
        }
        return k_ * pow(phi, exponent_);
    }

    /// ∫_min^Φ h; rises from 0 to mass() (not 1 unless the model is normalised).
    Real cdf(const Real& phi) const {
        detail::require_strength_argument(model, phi);
        if (!(phi > min_)) return Real(0);
        if (!(phi < max_)) return mass_;
        return k_ * integral(min_, phi);
    }

    /// ∫_Φ^max h, integrated as such (not mass - cdf): relative accuracy holds
    /// as Φ approaches max.
    Real survival(const Real& phi) const {
        detail::require_strength_argument(model, phi);
        if (!(phi > min_)) return mass_;
        if (!(phi < max_)) return Real(0);
        return k_ * integral(phi, max_);
    }

    /// Φ with cdf(Φ)/mass() = p [N]: inverts the normalised cdf, so samples
    /// come from a proper distribution even when mass() != 1.
    /// \param p in [0, 1]
    Real quantile(const Real& p) const {
        using std::exp;
        using std::pow;
        detail::require_probability(model, p);
        if (p == 0) return min_;
        if (p == 1) return max_;
        const Real b = exponent_ + 1;
        if (min_ == 0) return max_ * pow(p, 1 / b);  // only reachable with b > 0
        // Φ^b = min^b + p (max^b - min^b), written as min (1 + p expm1(bL))^{1/b}
        // with L = ln(max/min): continuous through b = 0 and free of cancellation near it.
        const Real L = boost::math::log1p((max_ - min_) / min_);
        if (b == 0) return min_ * exp(p * L);
        return min_ * exp(boost::math::log1p(p * boost::math::expm1(b * L)) / b);
    }

    /// Φmin [N].
    Real lower() const { return min_; }
    /// Φmax [N].
    Real upper() const { return max_; }
    /// k ∫_min^max Φ^a dΦ (dimensionless).
    Real mass() const { return mass_; }
    /// The prefactor k [N^{-1-exponent}].
    Real k() const { return k_; }
    /// The exponent a.
    Real exponent() const { return exponent_; }
    /// A copy with k divided by mass(), so that its mass is 1 (to rounding).
    power_law_strength normalised() const {
        return power_law_strength(k_ / mass_, exponent_, min_, max_);
    }

private:
    static constexpr const char* model = "power_law_strength";

    /// ∫_lo^hi t^a dt for 0 <= lo <= hi with b = a + 1, as the larger end's power
    /// times a relative difference: hi^b (−expm1(−bL))/b for b > 0, lo^b expm1(bL)/b
    /// for b < 0, with L = ln(hi/lo) as log1p((hi−lo)/lo) so that hi close to lo
    /// keeps its digits. The smaller end's power underflows first (a = 62.2 from
    /// 7.7e-6 N: lo^b = e^{−744.7}, a subnormal double rounded to e^{−744.4}, where
    /// the integral is e^{−450}): factored out, it put the mass 41 % off.
    Real integral(const Real& lo, const Real& hi) const {
        using std::pow;
        const Real b = exponent_ + 1;
        if (lo == 0) return pow(hi, b) / b;  // only reachable with b > 0
        const Real L = boost::math::log1p((hi - lo) / lo);
        if (b == 0) return L;
        if (b > 0) return pow(hi, b) * -boost::math::expm1(-b * L) / b;
        return pow(lo, b) * boost::math::expm1(b * L) / b;
    }

    Real k_;
    Real exponent_;
    Real min_;
    Real max_;
    Real mass_ = 0;
};

}  // namespace crushprob

#endif
