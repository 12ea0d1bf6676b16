#ifndef CRUSHPROB_STRENGTH_LOGNORMAL_HPP
#define CRUSHPROB_STRENGTH_LOGNORMAL_HPP

/// \file
/// Lognormal strength: ln Φ ~ Normal(μ, s²), independent of size.

#include <crushprob/core/error.hpp>
#include <crushprob/core/special_functions.hpp>
#include <crushprob/strength/dependence.hpp>
#include <crushprob/strength/detail/checks.hpp>
#include <crushprob/core/working_precision.hpp>

#include <boost/math/constants/constants.hpp>
#include <boost/math/special_functions/erf.hpp>
#include <boost/math/special_functions/fpclassify.hpp>

#include <cmath>
#include <limits>

namespace crushprob {

/// h(Φ) = exp(-(ln Φ - μ)²/(2s²)) / (Φ s √(2π)) on (0, ∞); mass 1.
template <class Real>
class lognormal_strength {
public:
    /// The floating-point type of arguments and results.
    using real_type = Real;
    /// strength_dependence::none: h(Φ) is the same for every grain size.
    static constexpr strength_dependence dependence = strength_dependence::none;

    /// \param log_mean μ, the mean of ln(Φ / 1 N), finite
    /// \param log_sd   s > 0, the standard deviation of ln Φ
    lognormal_strength(Real log_mean, Real log_sd) : log_mean_(log_mean), log_sd_(log_sd) {
        detail::require_finite(model, "log_mean", log_mean_);
        detail::require_positive(model, "log_sd", log_sd_);
    }

    /// h(Φ) [1/N]; 0 for Φ <= 0 and at +∞.
    Real pdf(const Real& phi) const {
        using std::exp;
        detail::require_strength_argument(model, phi);
        if (!(phi > 0) || (boost::math::isinf)(phi)) return Real(0);
        using W = detail::working_precision_t<Real>;
        const W z = standardised(phi);
        return Real(exp(-z * z / 2) * boost::math::constants::one_div_root_two_pi<W>() /
                    (W(log_sd_) * W(phi)));
    }
    /// erfc(-z/√2)/2 with z = (ln Φ - μ)/s: accurate in the lower tail.
    Real cdf(const Real& phi) const {
        detail::require_strength_argument(model, phi);
        if (!(phi > 0)) return Real(0);
        if ((boost::math::isinf)(phi)) return Real(1);
        using W = detail::working_precision_t<Real>;
        return Real(boost::math::erfc(-standardised(phi) / boost::math::constants::root_two<W>()) / 2);
    }
    /// ln H(Φ) = ln(erfc(−z/√2)/2), exact where H itself underflows, deep in the
    /// lower tail (ln H = −700 at z = −37; the log-space strength integral takes
    /// it there, where the log of a subnormal or zero H would lose P).
    Real log_cdf(const Real& phi) const {
        detail::require_strength_argument(model, phi);
        if (!(phi > 0)) return -std::numeric_limits<Real>::infinity();
        if ((boost::math::isinf)(phi)) return Real(0);
        using W = detail::working_precision_t<Real>;
        return Real(log_erfc(W(-standardised(phi) / boost::math::constants::root_two<W>())) -
                    boost::math::constants::ln_two<W>());
    }
    /// erfc(z/√2)/2, computed directly: accurate in the upper tail.
    Real survival(const Real& phi) const {
        detail::require_strength_argument(model, phi);
        if (!(phi > 0)) return Real(1);
        if ((boost::math::isinf)(phi)) return Real(0);
        using W = detail::working_precision_t<Real>;
        return Real(boost::math::erfc(standardised(phi) / boost::math::constants::root_two<W>()) / 2);
    }
    /// exp(μ - s√2 erfc⁻¹(2p)) [N]: the erfc⁻¹ form keeps small p accurate.
    /// quantile(0) = 0, quantile(1) = +∞. \param p in [0, 1]
    Real quantile(const Real& p) const {
        using std::exp;
        detail::require_probability(model, p);
        if (p == 0) return Real(0);
        if (p == 1) return detail::infinity<Real>();
        using W = detail::working_precision_t<Real>;
        return Real(exp(W(log_mean_) - W(log_sd_) * boost::math::constants::root_two<W>() *
                                           boost::math::erfc_inv(2 * W(p))));
    }

    /// 0 N.
    Real lower() const { return Real(0); }
    /// +∞.
    Real upper() const { return detail::infinity<Real>(); }
    /// Exactly 1.
    Real mass() const { return Real(1); }
    /// Already normalised: a copy.
    lognormal_strength normalised() const { return *this; }
    /// μ.
    Real log_mean() const { return log_mean_; }
    /// s.
    Real log_sd() const { return log_sd_; }

private:
    static constexpr const char* model = "lognormal_strength";

    /// z = (ln Φ - μ)/s in the working precision: erfc(z/√2) and e^{-z²/2}
    /// amplify the rounding of z by about z².
    detail::working_precision_t<Real> standardised(const Real& phi) const {
        using std::log;
        using W = detail::working_precision_t<Real>;
        return (log(W(phi)) - W(log_mean_)) / W(log_sd_);
    }

    Real log_mean_;
    Real log_sd_;
};

}  // namespace crushprob

#endif
