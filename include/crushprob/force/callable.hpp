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
    using real_type = Real;
    static constexpr bool size_conditional = false;

    explicit callable_force(Pdf pdf, Real domain_lower = Real(0), Real scale = Real(1))
        : pdf_(std::move(pdf)), domain_lower_(domain_lower), scale_(scale) {
        detail::require_non_negative("callable_force", "domain_lower", domain_lower);
        detail::require_positive("callable_force", "scale", scale);
    }

    Real domain_lower() const { return domain_lower_; }
    Real pdf(const Real& f) const {
        if (f < 0) return Real(0);
        return scale_ * detail::checked_density("callable_force", Real(pdf_(f)), f);
    }
    Real log_pdf(const Real& f) const {
        using std::log;
        return log(pdf(f));
    }
    Real survival(const Real& x) const {
        const Real from = x > 0 ? x : Real(0);
        return integrate_exp_sinh<Real>([&](const Real& f) { return pdf(f); }, from,
                                        detail::callable_survival_tolerance<Real>())
            .value;
    }
    Real log_survival(const Real& x) const {
        using std::log;
        return log(survival(x));
    }
    Real mass() const { return survival(Real(0)); }
    Real mean() const {
        return integrate_exp_sinh<Real>([&](const Real& f) { return f * pdf(f); }, Real(0),
                                        detail::callable_survival_tolerance<Real>())
                   .value / mass();
    }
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
    using real_type = Real;
    static constexpr bool size_conditional = true;

    explicit callable_conditional_force(Pdf pdf, Real domain_lower = Real(0))
        : pdf_(std::move(pdf)), domain_lower_(domain_lower) {
        detail::require_non_negative("callable_conditional_force", "domain_lower", domain_lower);
    }

    Real domain_lower() const { return domain_lower_; }
    Real pdf(const Real& f, const Real& radius_index) const {
        check_index(radius_index);
        if (f < 0) return Real(0);
        return detail::checked_density("callable_conditional_force", Real(pdf_(f, radius_index)), f);
    }
    Real log_pdf(const Real& f, const Real& radius_index) const {
        using std::log;
        return log(pdf(f, radius_index));
    }
    Real survival(const Real& x, const Real& radius_index) const {
        check_index(radius_index);
        const Real from = x > 0 ? x : Real(0);
        return integrate_exp_sinh<Real>([&](const Real& f) { return pdf(f, radius_index); }, from,
                                        detail::callable_survival_tolerance<Real>())
            .value;
    }
    Real log_survival(const Real& x, const Real& radius_index) const {
        using std::log;
        return log(survival(x, radius_index));
    }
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

template <class Real, class Pdf>
callable_force<Real, Pdf> make_callable_force(Pdf pdf, Real domain_lower = Real(0)) {
    return callable_force<Real, Pdf>(std::move(pdf), domain_lower);
}

template <class Real, class Pdf>
callable_conditional_force<Real, Pdf> make_callable_conditional_force(Pdf pdf, Real domain_lower = Real(0)) {
    return callable_conditional_force<Real, Pdf>(std::move(pdf), domain_lower);
}

}  // namespace crushprob

#endif
