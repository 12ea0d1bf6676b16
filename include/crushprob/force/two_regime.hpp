#ifndef CRUSHPROB_FORCE_TWO_REGIME_HPP
#define CRUSHPROB_FORCE_TWO_REGIME_HPP

/// \file
/// The size-conditional two-regime max-force pdf G(f, I_R) of the paper's Eq. 11.

#include <crushprob/core/error.hpp>
#include <crushprob/core/special_functions.hpp>
#include <crushprob/core/working_precision.hpp>

#include <boost/math/constants/constants.hpp>

#include <cmath>
#include <limits>

namespace crushprob {
namespace detail {

/// Eq. 11 as a function of u = f cos θ + I_R sin θ, with every constant formed
/// once (per model, not per evaluation) and in the form that cannot over- or
/// underflow: the model's members and the quadratures of crush_probability,
/// which evaluate it at their nodes without the argument checks, share these.
template <class Real>
struct two_regime_terms {
    Real cos_theta = 1, sin_theta = 0, mu = 0, sigma = 1, A2 = 0, B2 = -1, u_break = 0;
    /// ln(A1/(σ√2π)), ln(A1/(2 cos θ)): −∞ when A1 = 0.
    Real log_gauss = 0, log_gauss_weight = 0;
    /// ln(A2/(−B2 cos θ)) as a sum of logarithms (the quotient overflows for
    /// B2 = −1e-308), −∞ when A2 = 0; ln T, T = that factor times e^{B2 u_break},
    /// the mass of the exponential regime.
    Real log_tail_factor = 0, log_tail_mass = 0;
    /// ln A2, −∞ when A2 = 0.
    Real log_a2 = 0;
    /// 1/(σ√2), z_b = (u_break − μ)/(σ√2) and erfc(z_b).
    Real inverse_width = 1, z_break = 0, erfc_break = 0;
    /// A1/(2 cos θ) and T, for the one-erfc form of the survival.
    Real gauss_weight = 0, tail_mass = 0;
    /// Whether the survival below the break may be G (erfc(z) − erfc(z_b)) + T:
    /// that difference has an absolute error of a few ε·G·erfc(z), which T, a
    /// lower bound of the survival there, keeps a few ε relative when
    /// G erfc(z_b) ≤ 4T and T is a normal number; otherwise the log-space erfc
    /// difference, which has no such floor, is taken.
    bool one_erfc = false;

    two_regime_terms() = default;
    two_regime_terms(const Real& A1, const Real& mu_, const Real& sigma_, const Real& A2_, const Real& B2_,
                     const Real& theta_deg, const Real& u_break_)
        : mu(mu_), sigma(sigma_), A2(A2_), B2(B2_), u_break(u_break_) {
        using std::abs;
        using std::exp;
        using std::log;
        using std::sin;
        // cos θ = sin(90° − |θ|): near ±90° the difference 90 − |θ| is exact in
        // degrees, while cos of a rounded radian argument near π/2 loses
        // relative accuracy as 1/cos θ (6e-8 at θ = 89.9999999°).
        const Real degree = boost::math::constants::pi<Real>() / 180;
        cos_theta = sin((90 - abs(theta_deg)) * degree);
        sin_theta = sin(theta_deg * degree);
        const Real inf = std::numeric_limits<Real>::infinity();
        log_gauss = A1 > 0 ? Real(log(A1) - log(sigma) - log(boost::math::constants::root_two_pi<Real>())) : -inf;
        log_gauss_weight = A1 > 0 ? Real(log(A1) - log(2 * cos_theta)) : -inf;
        log_tail_factor = A2 > 0 ? Real(log(A2) - log(-B2) - log(cos_theta)) : -inf;
        log_tail_mass = log_tail_factor + B2 * u_break;
        log_a2 = A2 > 0 ? Real(log(A2)) : -inf;
        inverse_width = 1 / (sigma * boost::math::constants::root_two<Real>());
        z_break = (u_break - mu) * inverse_width;
        erfc_break = fast_erfc(z_break);
        gauss_weight = exp(log_gauss_weight);
        tail_mass = exp(log_tail_mass);
        one_erfc = A1 > 0 && tail_mass >= safe_log_threshold<Real>() && (boost::math::isfinite)(tail_mass) &&
                   (boost::math::isfinite)(gauss_weight) && gauss_weight * erfc_break <= 4 * tail_mass &&
                   (boost::math::isfinite)(inverse_width) && inverse_width > 0;
    }

    /// u at (f, I_R).
    Real u(const Real& f, const Real& radius_index) const { return f * cos_theta + radius_index * sin_theta; }

    /// ln G as a function of u (f ≥ 0 is the caller's).
    Real log_pdf(const Real& u) const {
        if (u <= u_break) {
            const Real z = (u - mu) / sigma;
            return log_gauss - z * z / 2;
        }
        return log_a2 + B2 * u;
    }

    /// A2 e^{B2 u} / e^{log_scale}, the exponential regime's density at u over a
    /// scale. The exponent is formed in the working precision, exponentiated by
    /// exp_of_working and A2 multiplied afterwards: e^{ln A2 + B2 u − log_scale} rounded in double is off by
    /// |ln A2 + B2 u − log_scale| ε relative, 1.3 ulp at the paper's break, and the
    /// shared-tail nest multiplies a whole regime by this one number
    /// (docs/performance.md, Eq. 13). Log-space where the product leaves the range.
    Real exponential_density(const Real& u, const Real& log_scale) const {
        using std::exp;
        using working = working_precision_t<Real>;
        if (!(A2 > 0)) return 0;
        const working exponent = working(B2) * working(u) - working(log_scale);
        const working value = working(A2) * exp_of_working<Real>(exponent);
        if ((boost::math::isfinite)(value) && value >= working((std::numeric_limits<Real>::min)()))
            return Real(value);
        return exp(Real(working(log_a2) + exponent));
    }

    /// The unnormalised survival below the break where `one_erfc` holds:
    /// G_w (erfc z − erfc z_b) + T itself.
    Real one_erfc_survival(const Real& u) const {
        return gauss_weight * (fast_erfc(Real((u - mu) * inverse_width)) - erfc_break) + tail_mass;
    }

    /// ln ∫_u^∞ G dv / cos θ, the unnormalised survival as a function of u.
    Real log_survival(const Real& u) const {
        using std::log;
        if (u >= u_break) return log_tail_factor + B2 * u;
        if (one_erfc) return log(one_erfc_survival(u));
        // ∫_u^{u_b} A1/(σ√2π) e^{-(v−μ)²/2σ²} dv / cos θ = A1/(2 cos θ) [erfc(z) − erfc(z_b)].
        // z by division here: 1/(σ√2) may overflow where (u − μ)/(σ√2) does not.
        const Real root2 = boost::math::constants::root_two<Real>();
        const Real log_gaussian = log_gauss_weight > -std::numeric_limits<Real>::infinity()
                                      ? Real(log_gauss_weight + log_erfc_difference(Real((u - mu) / (sigma * root2)),
                                                                                    Real((u_break - mu) / (sigma * root2))))
                                      : -std::numeric_limits<Real>::infinity();
        return log_sum_exp(log_gaussian, log_tail_mass);
    }
};

}  // namespace detail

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
    /// The floating-point type of arguments and results.
    using real_type = Real;
    /// True: every member takes the radius index I_R ∈ [0, 1] as a trailing argument.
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
        terms_ = detail::two_regime_terms<Real>(A1, mu, sigma, A2, B2, theta_deg, u_break);
    }

    /// Gaussian weight A1 ≥ 0.
    Real A1() const { return A1_; }
    /// Gaussian centre μ, in u (dimensionless).
    Real mu() const { return mu_; }
    /// Gaussian width σ > 0, in u.
    Real sigma() const { return sigma_; }
    /// Exponential prefactor A2 ≥ 0.
    Real A2() const { return A2_; }
    /// Exponential rate B2 < 0, per unit u.
    Real B2() const { return B2_; }
    /// Rotation θ of u = f cos θ + I_R sin θ, in degrees, in (−90, 90).
    Real theta_deg() const { return theta_deg_; }
    /// Break u_break between the Gaussian (u ≤ u_break) and exponential regimes.
    Real u_break() const { return u_break_; }
    /// Whether this is a normalised() copy (conditional mass one at every I_R).
    bool is_normalised() const { return normalised_; }
    /// The constants of Eq. 11 in u, formed once; what the quadratures evaluate.
    const detail::two_regime_terms<Real>& terms() const { return terms_; }
    /// Smallest normalised force of the domain: 0 (Eq. 11 holds on f ≥ 0).
    Real domain_lower() const { return Real(0); }

    /// f* where the regimes meet at this radius index, or −1 when every f ≥ 0 is exponential.
    Real break_point(const Real& radius_index) const {
        const Real f = (u_break_ - radius_index * terms_.sin_theta) / terms_.cos_theta;
        return f > 0 ? f : Real(-1);
    }

    /// ln G(f, I_R) at the normalised force f = F/F̄ and radius index
    /// I_R = (R − R_min)/(R_max − R_min); −∞ for f < 0. A normalised() copy
    /// subtracts ln S(0 | I_R).
    /// \throws invalid_parameter if radius_index is outside [0, 1] or NaN
    Real log_pdf(const Real& f, const Real& radius_index) const {
        check_index(radius_index);
        if (f < 0) return -std::numeric_limits<Real>::infinity();
        const Real value = terms_.log_pdf(terms_.u(f, radius_index));
        return normalised_ ? value - log_mass_unnormalised(radius_index) : value;
    }
    /// G(f, I_R) = exp(log_pdf(f, I_R)); 0 for f < 0.
    /// \throws invalid_parameter if radius_index is outside [0, 1] or NaN
    Real pdf(const Real& f, const Real& radius_index) const {
        using std::exp;
        return exp(log_pdf(f, radius_index));
    }

    /// ln S(x | I_R) = ln ∫_max(x,0)^∞ G(f, I_R) df in closed form (erfc pieces
    /// below the break, exponential above); x is a normalised force, any value.
    /// \throws invalid_parameter if radius_index is outside [0, 1] or NaN
    Real log_survival(const Real& x, const Real& radius_index) const {
        check_index(radius_index);
        const Real value = log_survival_unnormalised(x > 0 ? x : Real(0), radius_index);
        return normalised_ ? value - log_mass_unnormalised(radius_index) : value;
    }
    /// S(x | I_R) = exp(log_survival(x, I_R)).
    /// \throws invalid_parameter if radius_index is outside [0, 1] or NaN
    Real survival(const Real& x, const Real& radius_index) const {
        using std::exp;
        return exp(log_survival(x, radius_index));
    }
    /// G(x, I_R)/S(x | I_R), the decay rate of the survival at x; 0 for x < 0.
    /// \throws invalid_parameter if radius_index is outside [0, 1] or NaN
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
        const Real cos_theta_ = terms_.cos_theta;
        const Real u0 = radius_index * terms_.sin_theta;  // u at f = 0
        const Real shift = u0;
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
        return terms_.log_survival(terms_.u(x, radius_index));
    }

    Real A1_, mu_, sigma_, A2_, B2_, theta_deg_, u_break_;
    detail::two_regime_terms<Real> terms_;
    bool normalised_ = false;
};

}  // namespace crushprob

#endif
