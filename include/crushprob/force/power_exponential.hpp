#ifndef CRUSHPROB_FORCE_POWER_EXPONENTIAL_HPP
#define CRUSHPROB_FORCE_POWER_EXPONENTIAL_HPP

/// \file
/// The shifted power-exponential g(f) = (f+a)^b e^{-cf-d} of the paper's Eq. 1.

#include <crushprob/core/error.hpp>
#include <crushprob/core/incomplete_gamma_sum.hpp>
#include <crushprob/core/special_functions.hpp>
#include <crushprob/force/power_exponential_moments.hpp>

#include <boost/math/special_functions/gamma.hpp>

#include <cmath>
#include <limits>

namespace crushprob {

/// Shifted power-exponential pdf of the normalised max force, g(f) = (f+a)^b
/// e^{-cf-d} on f ≥ 0 (Eq. 1: a = 2.6, b = 53, c = 15, d = 54).
///
/// As printed, Eq. 1 has mass 0.39979: mass() and mean() expose that, and
/// normalised() returns the copy with d shifted by ln(mass). The survival is
/// the closed form S(x) = e^{ca−d} c^{−(b+1)} Γ(b+1, c(x+a)), evaluated in log
/// space because (f+a)^b overflows long before the product does.
template <class Real>
class power_exponential_force {
public:
    /// The floating-point type of arguments and results.
    using real_type = Real;
    /// False: g(f) does not depend on the grain size.
    static constexpr bool size_conditional = false;

    /// \param a shift ≥ 0 \param b power ≥ 0 \param c decay rate > 0 \param d offset, finite
    power_exponential_force(Real a, Real b, Real c, Real d) : a_(a), b_(b), c_(c), d_(d) {
        detail::require_non_negative("power_exponential_force", "a", a);
        detail::require_non_negative("power_exponential_force", "b", b);
        detail::require_positive("power_exponential_force", "c", c);
        detail::require_finite("power_exponential_force", "d", d);
        // The survival's closed form takes ln Γ(b+1), which Boost.Math would
        // report as an overflow_error past b ≈ 2.56e305 in double.
        if (!(boost::math::isfinite)(boost::math::lgamma(Real(b_ + 1), detail::overflow_to_infinity_policy())))
            detail::throw_invalid("power_exponential_force", "b",
                                  "must leave ln Γ(b+1) finite in the type (b below about 2.56e305 in double)",
                                  detail::format_value(b));
        using std::log;
        log_c_ = log(c_);
        log_prefactor_ = c_ * a_ - d_ - (b_ + 1) * log_c_;
        if (detail::is_integer_gamma_order(Real(b_ + 1)) && b_ + 1 <= detail::integer_gamma_ratio_polynomial<Real>::max_order)
            survival_sum_ = detail::integer_gamma_ratio_polynomial<Real>(static_cast<int>(b_ + 1));
        root_moment_ = detail::excess_moment_polynomial<Real>(a_, b_, c_, d_, Real(0.5));
    }

    /// Shift a ≥ 0 of the normalised force in (f+a)^b.
    Real a() const { return a_; }
    /// Power b ≥ 0.
    Real b() const { return b_; }
    /// Decay rate c > 0, per unit normalised force.
    Real c() const { return c_; }
    /// Offset d (finite) in the exponent; ln of the pdf's divisor.
    Real d() const { return d_; }
    /// Smallest normalised force of the domain: 0 (Eq. 1 holds on f ≥ 0).
    Real domain_lower() const { return Real(0); }

    /// ln g(f) = b ln(f+a) − cf − d at the normalised force f = F/F̄; −∞ for f < 0
    /// and f = +∞. Never throws.
    Real log_pdf(const Real& f) const {
        using std::log;
        // f = ∞ (a strength over a subnormal F̄) would give ∞ − ∞ below.
        if (f < 0 || f == std::numeric_limits<Real>::infinity()) return -std::numeric_limits<Real>::infinity();
        if (b_ == 0) return -c_ * f - d_;  // avoids 0·log(0) when a = f = 0
        return b_ * log(f + a_) - c_ * f - d_;
    }
    /// g(f) = (f+a)^b e^{-cf-d} for f ≥ 0, 0 for f < 0 and f = +∞; never throws.
    Real pdf(const Real& f) const {
        using std::exp;
        return exp(log_pdf(f));
    }
    /// ln S(x) = ln g(x) − ln c + ln(Γ(b+1, z) e^z z^{−b}), z = c(x+a): the closed
    /// form written relative to g(x), which avoids cancelling ln Γ(b+1) against
    /// (b+1) ln c.
    Real log_survival(const Real& x) const {
        const Real xc = x > 0 ? x : Real(0);
        const Real z = c_ * (xc + a_);
        // z beyond Real (x = Φ/F̄ for a subnormal F̄): the survival is e^{−z}-small, ln S = −∞.
        if (!(boost::math::isfinite)(z)) return -std::numeric_limits<Real>::infinity();
        if (z > 0 && b_ > 0 && survival_sum_.order() > 0) return log_pdf(xc) - log_c_ + survival_sum_.log_value(z);
        if (z > 0) return log_pdf(xc) - log_c_ + log_upper_incomplete_gamma_ratio(Real(b_ + 1), z);
        return log_prefactor_ + boost::math::lgamma(Real(b_ + 1));  // a = x = 0: Γ(b+1, 0) = Γ(b+1)
    }
    /// S(x) = ∫_max(x,0)^∞ g, the exponential of log_survival(); x is a normalised
    /// force, any value (x ≤ 0 gives the mass).
    Real survival(const Real& x) const {
        using std::exp;
        return exp(log_survival(x));
    }
    /// g(x)/S(x), the decay rate of the survival at x.
    Real hazard(const Real& x) const {
        using std::exp;
        return exp(log_pdf(x) - log_survival(x));
    }

    /// ∫_0^∞ g = S(0).
    Real mass() const { return survival(Real(0)); }
    /// ∫_0^∞ f g / mass. With M_k = ∫_0^∞ (f+a)^k g: M_1/M_0 = Γ(b+2, ca)/(c Γ(b+1, ca)),
    /// which is a · e^{r(b+2) − r(b+1)} in terms of the ratio r(s) = ln(Γ(s, ca) e^{ca} (ca)^{1−s}).
    Real mean() const {
        using std::exp;
        if (a_ == 0) return (b_ + 1) / c_;
        const Real z = c_ * a_;
        return a_ * exp(log_upper_incomplete_gamma_ratio(Real(b_ + 2), z) -
                        log_upper_incomplete_gamma_ratio(Real(b_ + 1), z)) - a_;
    }
    /// The finite sum of Γ(b+1, z) as a polynomial in 1/z, for an integer b + 1 of
    /// at most 64 (order() 0 otherwise): the survival's incomplete gamma in a few
    /// dozen multiply-adds, with its coefficients formed once, here.
    const detail::integer_gamma_ratio_polynomial<Real>& survival_sum() const { return survival_sum_; }
    /// The excess moment ∫_z^∞ (√x − √z) g(x) dx in closed form, for an integer b
    /// of at most 63 (serves() false otherwise): Eq. 7's strength 1/√Φ makes it of
    /// Eq. 1, and its coefficients are formed once, here.
    const detail::excess_moment_polynomial<Real>& root_excess_moment() const { return root_moment_; }
    /// A copy with mass one: d shifted by ln(mass). Throws invalid_parameter
    /// naming d where ln(mass) and d cancel beyond what Real resolves (|d| past
    /// about 1/√ε, e.g. d = −1e308 with ln(mass) = 1e308): the copy's mass
    /// would then be off by more than √ε, and it is not returned.
    power_exponential_force normalised() const {
        using std::abs;
        using std::sqrt;
        const Real log_mass = log_survival(Real(0));
        power_exponential_force unit(a_, b_, c_, d_ + log_mass);
        const Real log_mass_left = unit.log_survival(Real(0));
        if (!(abs(log_mass_left) <= sqrt(boost::math::tools::epsilon<Real>())))
            detail::throw_invalid("power_exponential_force", "d",
                                  "cancels ln(mass) = " + detail::format_value(log_mass) +
                                      " beyond the precision of the type: normalised, the mass would be e^" +
                                      detail::format_value(log_mass_left) + ", not 1",
                                  detail::format_value(d_));
        return unit;
    }

private:
    Real a_, b_, c_, d_;
    Real log_c_;
    Real log_prefactor_;
    detail::integer_gamma_ratio_polynomial<Real> survival_sum_{0};
    detail::excess_moment_polynomial<Real> root_moment_;
};

}  // namespace crushprob

#endif
