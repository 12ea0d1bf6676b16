#ifndef CRUSHPROB_FORCE_TWO_REGIME_HPP
#define CRUSHPROB_FORCE_TWO_REGIME_HPP

/// \file
/// The size-conditional two-regime max-force pdf G(f, I_R) of the paper's Eq. 11.

#include <crushprob/core/error.hpp>
#include <crushprob/core/special_functions.hpp>

#include <boost/math/constants/constants.hpp>

#include <cmath>
#include <limits>

namespace crushprob {

/// G(f, I_R) of Eq. 11, a Gaussian in u = f cos θ + I_R sin θ up to u_break
/// and an exponential decay above it:
///   G = A1/(σ√(2π)) e^{−(u−μ)²/2σ²}  for u ≤ u_break,
///   G = A2 e^{B2 u}                  for u > u_break,
/// on f ≥ 0 (paper: A1 = 0.74, μ = 0.40, σ = 0.34, A2 = 20.3, B2 = −4.67,
/// θ = −41.6°, u_break = 0.9).
///
/// As printed the conditional mass S(0 | I_R) is not one (0.888 at I_R = 0,
/// 1.006 at 1); normalised() returns the copy that divides by it for each I_R.
/// The survival is closed form: an erfc difference below the break plus the
/// exponential piece above it, split at f* = (u_break − I_R sin θ)/cos θ.
template <class Real>
class two_regime_force {
public:
    using real_type = Real;
    static constexpr bool size_conditional = true;

    /// \param A1 Gaussian weight ≥ 0 \param mu Gaussian centre (in u), finite
    /// \param sigma Gaussian width > 0 \param A2 exponential prefactor ≥ 0
    /// \param B2 exponential rate < 0 \param theta_deg rotation θ in degrees, |θ| < 90
    /// \param u_break break between the regimes, finite
    two_regime_force(Real A1, Real mu, Real sigma, Real A2, Real B2, Real theta_deg, Real u_break)
        : A1_(A1), mu_(mu), sigma_(sigma), A2_(A2), B2_(B2), theta_deg_(theta_deg), u_break_(u_break) {
        const char* model = "two_regime_force";
        detail::require_non_negative(model, "A1", A1);
        detail::require_finite(model, "mu", mu);
        detail::require_positive(model, "sigma", sigma);
        detail::require_non_negative(model, "A2", A2);
        detail::require_finite(model, "B2", B2);
        if (!(B2 < 0)) detail::throw_invalid(model, "B2", "must be negative (a decaying tail)", detail::format_value(B2));
        detail::require_finite(model, "theta_deg", theta_deg);
        // cos θ > 0 keeps u increasing in f, so the exponential regime is the tail.
        if (!(theta_deg > -90 && theta_deg < 90))
            detail::throw_invalid(model, "theta_deg", "must lie in (-90, 90)", detail::format_value(theta_deg));
        detail::require_finite(model, "u_break", u_break);
        if (A1 == 0 && A2 == 0) detail::throw_invalid(model, "A2", "must be positive when A1 = 0 (zero mass)", "0");
        using std::cos;
        using std::sin;
        // cos θ = sin(90° − |θ|): near ±90° the difference 90 − |θ| is exact in
        // degrees, while cos of a rounded radian argument near π/2 loses
        // relative accuracy as 1/cos θ (6e-8 at θ = 89.9999999°).
        using std::abs;
        const Real degree = boost::math::constants::pi<Real>() / 180;
        cos_theta_ = sin((90 - abs(theta_deg)) * degree);
        sin_theta_ = sin(theta_deg * degree);
    }

    Real A1() const { return A1_; }
    Real mu() const { return mu_; }
    Real sigma() const { return sigma_; }
    Real A2() const { return A2_; }
    Real B2() const { return B2_; }
    Real theta_deg() const { return theta_deg_; }
    Real u_break() const { return u_break_; }
    bool is_normalised() const { return normalised_; }
    Real domain_lower() const { return Real(0); }

    /// f* where the regimes meet at this radius index, or −1 when every f ≥ 0 is exponential.
    Real break_point(const Real& radius_index) const {
        const Real f = (u_break_ - radius_index * sin_theta_) / cos_theta_;
        return f > 0 ? f : Real(-1);
    }

    Real log_pdf(const Real& f, const Real& radius_index) const {
        using std::log;
        check_index(radius_index);
        if (f < 0) return -std::numeric_limits<Real>::infinity();
        const Real u = f * cos_theta_ + radius_index * sin_theta_;
        Real value;
        if (u <= u_break_) {
            const Real z = (u - mu_) / sigma_;
            value = log(A1_) - log(sigma_) - log(boost::math::constants::root_two_pi<Real>()) - z * z / 2;
        } else {
            value = log(A2_) + B2_ * u;
        }
        return normalised_ ? value - log_mass_unnormalised(radius_index) : value;
    }
    Real pdf(const Real& f, const Real& radius_index) const {
        using std::exp;
        return exp(log_pdf(f, radius_index));
    }

    Real log_survival(const Real& x, const Real& radius_index) const {
        check_index(radius_index);
        const Real value = log_survival_unnormalised(x > 0 ? x : Real(0), radius_index);
        return normalised_ ? value - log_mass_unnormalised(radius_index) : value;
    }
    Real survival(const Real& x, const Real& radius_index) const {
        using std::exp;
        return exp(log_survival(x, radius_index));
    }
    Real hazard(const Real& x, const Real& radius_index) const {
        using std::exp;
        return exp(log_pdf(x, radius_index) - log_survival(x, radius_index));
    }

    /// ∫_0^∞ G(f, I_R) df.
    Real mass(const Real& radius_index) const {
        using std::exp;
        return exp(log_survival(Real(0), radius_index));
    }

    /// ∫_0^∞ f G df / mass, closed form: with z = (u−μ)/σ and φ, Φ the standard
    /// normal pdf and cdf, the Gaussian piece gives A1/cos²θ [(μ − I sin θ)ΔΦ + σ(φ(z0) − φ(zb))]
    /// and the exponential piece A2/cos²θ e^{B2 u1} [(u1 − I sin θ)/(−B2) + 1/B2²].
    Real mean(const Real& radius_index) const {
        using std::exp;
        check_index(radius_index);
        const Real u0 = radius_index * sin_theta_;  // u at f = 0
        const Real shift = radius_index * sin_theta_;
        Real moment = 0;
        if (u0 < u_break_ && A1_ > 0) {
            const Real root2 = boost::math::constants::root_two<Real>();
            const Real z0 = (u0 - mu_) / sigma_;
            const Real zb = (u_break_ - mu_) / sigma_;
            const Real normal_cdf_difference = (boost::math::erfc(-zb / root2) - boost::math::erfc(-z0 / root2)) / 2;
            const Real phi0 = exp(-z0 * z0 / 2) / boost::math::constants::root_two_pi<Real>();
            const Real phib = exp(-zb * zb / 2) / boost::math::constants::root_two_pi<Real>();
            moment += A1_ / (cos_theta_ * cos_theta_) * ((mu_ - shift) * normal_cdf_difference + sigma_ * (phi0 - phib));
        }
        const Real u1 = u0 > u_break_ ? u0 : u_break_;
        moment += A2_ / (cos_theta_ * cos_theta_) * exp(B2_ * u1) * ((u1 - shift) / (-B2_) + 1 / (B2_ * B2_));
        return moment / exp(log_survival_unnormalised(Real(0), radius_index));
    }

    /// A copy whose conditional pdf has mass one at every radius index.
    two_regime_force normalised() const {
        two_regime_force copy = *this;
        copy.normalised_ = true;
        return copy;
    }

private:
    static void check_index(const Real& radius_index) {
        if (!(radius_index >= 0 && radius_index <= 1))
            detail::throw_invalid("two_regime_force", "radius_index", "must lie in [0, 1]",
                                  detail::format_value(radius_index));
    }

    Real log_mass_unnormalised(const Real& radius_index) const {
        return log_survival_unnormalised(Real(0), radius_index);
    }

    Real log_survival_unnormalised(const Real& x, const Real& radius_index) const {
        using std::log;
        const Real u = x * cos_theta_ + radius_index * sin_theta_;
        // Logarithms of the factors, not of the quotient: A2/(−B2 cos θ) overflows
        // for a slowly decaying tail (B2 = −1e-308) where the survival need not.
        const Real log_tail_factor = log(A2_) - log(-B2_) - log(cos_theta_);
        if (u >= u_break_) return log_tail_factor + B2_ * u;
        // ∫_u^{u_b} A1/(σ√2π) e^{-(v−μ)²/2σ²} dv / cos θ = A1/(2 cos θ) [erfc(z) − erfc(z_b)].
        const Real root2 = boost::math::constants::root_two<Real>();
        const Real log_gaussian =
            A1_ > 0 ? log(A1_) - log(2 * cos_theta_) +
                          log_erfc_difference(Real((u - mu_) / (sigma_ * root2)),
                                              Real((u_break_ - mu_) / (sigma_ * root2)))
                    : -std::numeric_limits<Real>::infinity();
        const Real log_exponential = A2_ > 0 ? log_tail_factor + B2_ * u_break_ : -std::numeric_limits<Real>::infinity();
        return log_sum_exp(log_gaussian, log_exponential);
    }

    Real A1_, mu_, sigma_, A2_, B2_, theta_deg_, u_break_;
    Real cos_theta_ = 1, sin_theta_ = 0;
    bool normalised_ = false;
};

}  // namespace crushprob

#endif
