#ifndef CRUSHPROB_PROBABILITY_HPP
#define CRUSHPROB_PROBABILITY_HPP

/// \file
/// Scenes (a force, a strength and a size model) and the probability of one
/// crush P(F̄) they imply: Eqs. 5/6 and 12/13 of Marketos & Bolton (2007).
///
/// P(F̄) is at most a triple integral over size, strength and force. Each
/// model tells at compile time which of them it removes:
///  - no size integral when neither force nor strength depends on size;
///  - no strength integral when strength is deterministic given size (Eq. 15);
///  - no force integral: every force model provides its survival S(x) directly;
///  - no integral at all for an exponential tail with a power-law strength.

#include <crushprob/core/bounded_gauss_legendre.hpp>
#include <crushprob/core/error.hpp>
#include <crushprob/core/gauss_kronrod.hpp>
#include <crushprob/core/incomplete_gamma_sum.hpp>
#include <crushprob/core/quadrature.hpp>
#include <crushprob/core/result.hpp>
#include <crushprob/core/special_functions.hpp>
#include <crushprob/core/working_precision.hpp>
#include <crushprob/force/callable.hpp>
#include <crushprob/force/exponential_tail.hpp>
#include <crushprob/force/power_exponential.hpp>
#include <crushprob/force/two_regime.hpp>
#include <crushprob/shared_tail_nest.hpp>
#include <crushprob/size/uniform_radius.hpp>
#include <crushprob/strength/characteristic_stress.hpp>
#include <crushprob/strength/dependence.hpp>
#include <crushprob/strength/power_law.hpp>
#include <crushprob/strength/uniform.hpp>
#include <crushprob/strength/weibull.hpp>
#include <crushprob/strength/weibull_characteristic_stress.hpp>

#include <boost/math/quadrature/gauss.hpp>
#include <boost/math/special_functions/gamma.hpp>
#include <boost/math/special_functions/log1p.hpp>
#include <boost/math/tools/roots.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>
#include <utility>
#include <vector>

namespace crushprob {

/// Marks a scene without a size model.
struct no_size_model {};

/// One combination of a force model, a strength model and (optionally) a size model.
template <class Force, class Strength, class Size = no_size_model>
struct scene {
    /// The floating-point type of the scene, the force model's.
    using real_type = typename Force::real_type;
    /// The max-force model, g(f) or g(f | I_R), of the normalised force f = F/F̄.
    Force force;
    /// The strength model, h(Φ), h(Φ | R) or Φ(R), of the crushing force Φ [N].
    Strength strength;
    /// The size model k(I_R) of the radius index, or no_size_model.
    Size size;
};

/// A scene of a force and a strength model, without a size model; never throws.
/// \param force max-force model of f = F/F̄
/// \param strength strength model of Φ [N]
template <class Force, class Strength>
scene<Force, Strength> make_scene(Force force, Strength strength) {
    return {std::move(force), std::move(strength), no_size_model{}};
}

/// A scene of a force, a strength and a size model; never throws.
/// \param force max-force model of f = F/F̄
/// \param strength strength model of Φ [N]
/// \param size size model k(I_R) of the radius index
template <class Force, class Strength, class Size>
scene<Force, Strength, Size> make_scene(Force force, Strength strength, Size size) {
    return {std::move(force), std::move(strength), std::move(size)};
}

namespace detail {

template <class Force, class Real, class = void>
struct has_break_point : std::false_type {};
template <class Force, class Real>
struct has_break_point<Force, Real, std::void_t<decltype(std::declval<const Force&>().break_point(std::declval<Real>()))>>
    : std::true_type {};

/// Whether the scene's P needs the integral over the radius index.
template <class Force, class Strength>
constexpr bool needs_size_integral =
    Force::size_conditional || Strength::dependence != strength_dependence::none;

/// A log-space integral with its relative error and cost.
template <class Real>
struct log_integral {
    Real log_value = -std::numeric_limits<Real>::infinity();
    /// The value itself where it is a normal number (else 0): as e^{shift}·sum it
    /// keeps the accuracy of the sum, which e^{ln value} would lose to the rounding
    /// of ln value (ε|ln P| relative: 3e-14 at P = 1e-65).
    Real value = 0;
    Real rel_error = 0;
    /// The relative error rounding alone leaves: ε times the size of the largest
    /// log-space terms the integrand was formed from (not covered by rel_error,
    /// which measures the quadrature).
    Real rounding = 0;
    std::size_t evaluations = 0;
    bool within_domain = true;
};

/// e^{shift}·sum where e^{shift} is a normal number, else 0 (the caller then
/// takes e^{ln value}). The rounding of shift cancels: the integrand carried e^{−shift}.
template <class Real>
Real scaled_value(const Real& shift, const Real& sum) {
    using std::exp;
    const Real scale = exp(shift);
    return scale >= safe_log_threshold<Real>() && (boost::math::isfinite)(scale) ? Real(scale * sum) : Real(0);
}

/// ln and √ for any real type in member initialisers, where no using-declaration can go.
template <class Real>
Real log_of(const Real& v) {
    using std::log;
    return log(v);
}
template <class Real>
Real exp_of(const Real& v) {
    using std::exp;
    return exp(v);
}
template <class Real>
Real sqrt_of(const Real& v) {
    using std::sqrt;
    return sqrt(v);
}

/// erfc(√t), t = βΦ/F̄. erfc(a) turns a relative error η of a into about
/// 2a²η of its value, and a² = t reaches hundreds here: so t is formed in the
/// working precision (long double for double), and the rounding r of the root
/// a = √t in Real is taken back by the Taylor term erfc(a + r) ≈ erfc(a) −
/// r (2/√π) e^{−a²}. Its exponential comes from erfc(a) itself:
/// (2/√π) e^{−a²} = erfc(a) (a + √(a² + c)) with c between 4/π and 2 (the bounds
/// of Birnbaum and of Komatsu on the Mills ratio); c = 2 misses the term by
/// under (2 − 4/π) / (2 (a + 1.1)²) of itself, and the term is ε(a² + a) of
/// erfc(a) at most, so that leaves under 0.4ε.
/// The root itself is taken from t formed in Real (two more roundings, which
/// the Taylor term takes back with the root's own: |r| stays under εa, and the
/// second-order remainder, about 2ε²t², is far below ε), so that erfc(a), the longest
/// chain, does not wait for the working precision's division and root: x87
/// arithmetic on that chain was a quarter of a point of Eq. 8. Where βΦ or t in
/// Real is not a normal number (out of Real's range, or bits lost below it: a
/// subnormal βΦ over a subnormal F̄ gives a normal t good to a few digits, whose
/// root the first-order term could not mend), the root of the working t.
template <class Real>
struct erfc_of_root {
    using working = working_precision_t<Real>;
    working t;
    Real root, root_rounding, erfc_of_rounded_root;

    erfc_of_root(const Real& beta, const Real& phi, const Real& mean_force)
        : t(working(beta) * working(phi) / working(mean_force)), root(root_of(Real(beta * phi), mean_force, t)),
          root_rounding(Real((t - working(root) * working(root)) / (2 * working(root)))),
          erfc_of_rounded_root(fast_erfc(root)) {}

    static Real root_of(const Real& product, const Real& mean_force, const working& t_working) {
        const Real t_in_real = product / mean_force;
        return (boost::math::isnormal)(product) && (boost::math::isnormal)(t_in_real) ? sqrt_of(t_in_real)
                                                                                      : Real(sqrt_of(t_working));
    }

    /// r (2/√π) e^{−a²} / erfc(a), the relative size of the Taylor term.
    Real relative_correction() const { return root_rounding * (root + sqrt_of(Real(root * root + 2))); }
    /// erfc(√t) with the root's rounding taken back.
    Real value() const { return erfc_of_rounded_root * (1 - relative_correction()); }
};

template <class Force, class Real>
Real force_log_survival(const Force& force, const Real& x, const Real& radius_index) {
    if constexpr (Force::size_conditional)
        return force.log_survival(x, radius_index);
    else
        return force.log_survival(x);
}

/// The regime break of the force in f at this radius index, or −1.
template <class Force, class Real>
Real force_break_point(const Force& force, const Real& radius_index) {
    if constexpr (has_break_point<Force, Real>::value) {
        if constexpr (Force::size_conditional)
            return force.break_point(radius_index);
        else
            return force.break_point();
    } else {
        (void)force;
        (void)radius_index;
        return Real(-1);
    }
}

/// The force at one radius index as the quadratures evaluate it: ln g, ln S and
/// the regime break. Specialisations hoist per-model constants out of the node
/// loops and use cheaper exact forms; this generic one forwards to the model.
template <class Force>
struct is_callable_force : std::false_type {};
template <class Real, class Pdf>
struct is_callable_force<callable_force<Real, Pdf>> : std::true_type {};
template <class Real, class Pdf>
struct is_callable_force<callable_conditional_force<Real, Pdf>> : std::true_type {};

template <class Force, class Real>
struct bound_force {
    /// Whether ln S costs about as much as ln g (false for user pdfs, whose survival
    /// is an exp–sinh quadrature: the composition then avoids it where it can).
    static constexpr bool cheap_survival = !is_callable_force<Force>::value;
    const Force& model;
    Real index;
    bound_force(const Force& m, const Real& radius_index) : model(m), index(radius_index) {}
    void rebind(const Real& radius_index) { index = radius_index; }
    Real log_pdf(const Real& x) const {
        if constexpr (Force::size_conditional) return model.log_pdf(x, index);
        else return model.log_pdf(x);
    }
    Real log_survival(const Real& x) const { return force_log_survival(model, x, index); }
    Real break_point() const { return force_break_point(model, index); }
    Real domain_lower() const { return model.domain_lower(); }
    /// e^{ln S(x) − shift}, for integrands scaled by e^{shift}; `inverse_scale` is
    /// e^{−shift} where that is a normal number, else 0 (models that can form S
    /// without its logarithm use it).
    Real scaled_survival(const Real& x, const Real& shift, const Real& inverse_scale) const {
        using std::exp;
        (void)inverse_scale;
        const Real v = log_survival(x);
        return v == -std::numeric_limits<Real>::infinity() ? Real(0) : Real(exp(v - shift));
    }
    /// The size of the largest terms that ln g(x) is summed from: its rounding,
    /// about ε times that, is the floor of the integrand's relative accuracy
    /// (ln g itself where the model's terms are not known).
    Real log_term_magnitude(const Real& x) const {
        using std::abs;
        const Real v = log_pdf(x);
        return (boost::math::isfinite)(v) ? Real(abs(v)) : Real(0);
    }
};

/// g(x) e^{−shift}, for integrands scaled by e^{shift}: the force's own form
/// where it has one (scaled_pdf), else from its ln g.
template <class ForceAt, class Real, class = void>
struct has_scaled_pdf : std::false_type {};
template <class ForceAt, class Real>
struct has_scaled_pdf<ForceAt, Real,
                      std::void_t<decltype(std::declval<const ForceAt&>().scaled_pdf(Real(0), Real(0)))>>
    : std::true_type {};
template <class ForceAt, class Real>
Real scaled_pdf(const ForceAt& g, const Real& x, const Real& shift) {
    using std::exp;
    if constexpr (has_scaled_pdf<ForceAt, Real>::value) {
        return g.scaled_pdf(x, shift);
    } else {
        const Real v = g.log_pdf(x);
        return v == -std::numeric_limits<Real>::infinity() ? Real(0) : Real(exp(v - shift));
    }
}

template <class Force, class Real, class = void>
struct has_direct_pdf : std::false_type {};
template <class Force, class Real>
struct has_direct_pdf<Force, Real, std::void_t<decltype(std::declval<const Force&>().tail(Real(0), Real(0)))>>
    : std::true_type {};

template <class Force, class Real>
struct force_at : bound_force<Force, Real> {
    using bound_force<Force, Real>::bound_force;
};

/// User pdfs: g itself (its logarithm would only be exponentiated again), and
/// the tail ∫_x^∞ g by exp–sinh at the tolerance the caller needs rather than
/// the model's near-ε one.
template <class Real, class Pdf>
struct force_at<callable_force<Real, Pdf>, Real> : bound_force<callable_force<Real, Pdf>, Real> {
    using bound_force<callable_force<Real, Pdf>, Real>::bound_force;
    using bound_force<callable_force<Real, Pdf>, Real>::model;
    Real pdf(const Real& x) const { return model.pdf(x); }
    quadrature_result<Real> tail(const Real& x, const Real& tolerance) const {
        return integrate_exp_sinh<Real>([&](const Real& f) { return model.pdf(f); }, x, tolerance);
    }
};

/// Eq. 1: for integer b the incomplete gamma of the survival is a finite sum of
/// positive terms, some 50 multiplications instead of Boost's series and
/// continued fractions (which cost microseconds at order 54).
template <class Real>
struct force_at<power_exponential_force<Real>, Real> : bound_force<power_exponential_force<Real>, Real> {
    using bound_force<power_exponential_force<Real>, Real>::model;
    Real log_c;
    int order;  // b + 1 when it is an integer the sum serves, else 0
    // b when it is an integer from 1 to 64, else 0; ln of the largest Real; and the
    // range of x + a where (x + a)^b stays within half the exponent range, so that
    // with an exponential factor in [e^{−(log_max − 1)}, e^{log_max/2}] the product
    // overflows nowhere and the exponential underflows nowhere.
    int power;
    Real log_max, power_base_min, power_base_max;
    force_at(const power_exponential_force<Real>& m, const Real& radius_index)
        : bound_force<power_exponential_force<Real>, Real>(m, radius_index), log_c(log_of(m.c())),
          order(is_integer_gamma_order(Real(m.b() + 1)) ? static_cast<int>(m.b() + 1) : 0),
          power(m.b() >= 1 && m.b() <= 64 && is_integer_gamma_order(m.b()) ? static_cast<int>(m.b()) : 0),
          log_max(log_of(boost::math::tools::max_value<Real>())),
          power_base_min(power > 0 ? exp_of(Real(-log_max / 2 / power)) : Real(0)),
          power_base_max(power > 0 ? exp_of(Real(log_max / 2 / power)) : Real(0)) {}
    /// g(x) e^{−shift} = (x + a)^b e^{−cx−d−shift}, for an integer b by repeated
    /// squaring: one exponential and no logarithm at a node. Its rounding, under
    /// bε for the power, is below the ε b |ln(x + a)| of the log-space form, whose
    /// bound log_term_magnitude gives; out of range, the log-space form.
    Real scaled_pdf(const Real& x, const Real& shift) const {
        using std::exp;
        const Real y = x + model.a();
        const Real exponent = -model.c() * x - model.d() - shift;
        if (power > 0 && x >= 0 && y >= power_base_min && y <= power_base_max && exponent > 1 - log_max &&
            exponent < log_max / 2)
            return integer_power(y, power) * exp(exponent);
        const Real v = this->log_pdf(x);
        return v == -std::numeric_limits<Real>::infinity() ? Real(0) : Real(exp(v - shift));
    }
    Real log_survival(const Real& x) const {
        const Real xc = x > 0 ? x : Real(0);
        const Real z = model.c() * (xc + model.a());
        if (order > 0 && z > 0 && model.b() > 0)
            return model.log_pdf(xc) - log_c +
                   (model.survival_sum().order() > 0 ? model.survival_sum().log_value(z)
                                                      : log_upper_gamma_ratio_integer(order, z));
        return model.log_survival(x);
    }
    /// b ln(x + a), cx and d: each carries its rounding into ln g (|d| reaches 1e4).
    /// |ln(x + a)| from the binary exponent, (|e| + 1) ln 2 ≥ |ln y| for y = m 2^e:
    /// a bound is all a rounding estimate needs, and it costs no logarithm.
    Real log_term_magnitude(const Real& x) const {
        using std::abs;
        using std::frexp;
        const Real xc = x > 0 && (boost::math::isfinite)(x) ? x : Real(0);
        const Real y = xc + model.a();
        int exponent = 0;
        if (y > 0) (void)frexp(y, &exponent);
        const Real log_size = y > 0 ? Real((std::abs(exponent) + 1) * boost::math::constants::ln_two<Real>()) : Real(0);
        return model.b() * log_size + model.c() * xc + abs(model.d());
    }
};

/// Eq. 2: ln α and βx.
template <class Real>
struct force_at<exponential_tail_force<Real>, Real> : bound_force<exponential_tail_force<Real>, Real> {
    using bound_force<exponential_tail_force<Real>, Real>::bound_force;
    using bound_force<exponential_tail_force<Real>, Real>::model;
    Real log_term_magnitude(const Real& x) const {
        using std::abs;
        using std::log;
        const Real xc = (boost::math::isfinite)(x) ? x : Real(0);
        return abs(log(model.alpha())) + model.beta() * abs(xc);
    }
};

/// Eq. 11 at one radius index: the model's own evaluators in u
/// (detail::two_regime_terms, whose constants the model formed once), without
/// its argument checks, with the offset I sin θ of u and, for the normalised
/// model, ln S(0 | I) formed once per radius index.
template <class Real>
struct force_at<two_regime_force<Real>, Real> : bound_force<two_regime_force<Real>, Real> {
    using bound_force<two_regime_force<Real>, Real>::model;
    using bound_force<two_regime_force<Real>, Real>::index;
    const two_regime_terms<Real>& terms;
    Real u0 = 0, log_norm = 0, norm = 1;

    force_at(const two_regime_force<Real>& m, const Real& radius_index)
        : bound_force<two_regime_force<Real>, Real>(m, radius_index), terms(m.terms()) {
        rebind(radius_index);
    }
    /// Moves to another radius index: only the offset of u (and the norm) move.
    void rebind(const Real& radius_index) {
        index = radius_index;
        u0 = radius_index * terms.sin_theta;
        if (model.is_normalised()) {
            using std::exp;
            log_norm = terms.log_survival(u0);
            norm = exp(-log_norm);
        }
    }
    Real log_pdf(const Real& x) const {
        if (x < 0) return -std::numeric_limits<Real>::infinity();
        return terms.log_pdf(Real(x * terms.cos_theta + u0)) - log_norm;
    }
    Real log_survival(const Real& x) const {
        return terms.log_survival(Real((x > 0 ? x : Real(0)) * terms.cos_theta + u0)) - log_norm;
    }
    /// Below the break, G (erfc(z) − erfc(z_b)) + T itself: no logarithm to take
    /// and exponentiate again.
    Real scaled_survival(const Real& x, const Real& shift, const Real& inverse_scale) const {
        using std::exp;
        const Real u = (x > 0 ? x : Real(0)) * terms.cos_theta + u0;
        if (u < terms.u_break && terms.one_erfc && inverse_scale > 0)
            return terms.one_erfc_survival(u) * norm * inverse_scale;
        const Real v = terms.log_survival(u) - log_norm;
        return v == -std::numeric_limits<Real>::infinity() ? Real(0) : Real(exp(v - shift));
    }
    Real log_term_magnitude(const Real& x) const {
        using std::abs;
        const Real u = (boost::math::isfinite)(x) ? Real(x * terms.cos_theta + u0) : u0;
        auto size = [](const Real& v) { return (boost::math::isfinite)(v) ? Real(abs(v)) : Real(0); };
        if (u <= terms.u_break) {
            const Real z = (u - terms.mu) / terms.sigma;
            return size(terms.log_gauss) + size(Real(z * z / 2)) + size(log_norm);
        }
        return size(terms.log_a2) + size(Real(terms.B2 * u)) + size(log_norm);
    }
};

/// What a strength at one radius derives from its cdf unless it knows better:
/// ln H (the log-space strength integral, where H underflows, takes it), and
/// both at Φ = x F̄ (models whose cdf is a function of ln Φ take x and F̄ apart:
/// for a subnormal F̄ the product keeps a few bits only).
template <class Derived, class Real>
struct strength_cdf_forms {
    Real log_cdf(const Real& phi) const {
        using std::log;
        return log(self().cdf(phi));
    }
    Real log_cdf_of(const Real& x, const Real& mean_force) const { return self().log_cdf(Real(x * mean_force)); }
    Real cdf_of(const Real& x, const Real& mean_force) const { return self().cdf(Real(x * mean_force)); }
    /// H/mass at Φ = x F̄, the by-parts integrand's factor.
    Real normalised_cdf_of(const Real& x, const Real& mean_force, const Real& mass) const {
        return self().cdf_of(x, mean_force) / mass;
    }

private:
    const Derived& self() const { return static_cast<const Derived&>(*this); }
};

/// Whether a strength model gives ln H(Φ) itself (`log_cdf(Φ)`), exact where H
/// underflows; the log-space strength integral takes it instead of ln of the cdf.
template <class Strength, class Real, class = void>
struct has_log_cdf : std::false_type {};
template <class Strength, class Real>
struct has_log_cdf<Strength, Real, std::void_t<decltype(std::declval<const Strength&>().log_cdf(std::declval<const Real&>()))>>
    : std::true_type {};

/// Whether a strength model's range is finite above by its construction (the
/// uniform and the power law require a finite max): strength_cuts then has
/// nothing to cut, and its quantile is not instantiated (doing so for the power
/// law changed g++'s inlining of a unit holding every scene: +62 instructions
/// per Eq. 15 point in bench/callgrind_driver.cpp).
template <class Strength>
struct bounded_above_by_construction : std::false_type {};
template <class Real>
struct bounded_above_by_construction<uniform_strength<Real>> : std::true_type {};
template <class Real>
struct bounded_above_by_construction<power_law_strength<Real>> : std::true_type {};

/// The strength at one radius: support, mass and cdf, with the radius passed only
/// to size-conditional models. Specialisations keep per-radius constants.
template <class Strength, class Real>
struct strength_at : strength_cdf_forms<strength_at<Strength, Real>, Real> {
    const Strength& model;
    Real radius;
    strength_at(const Strength& m, const Real& r) : model(m), radius(r) {}
    Real lower() const {
        if constexpr (Strength::dependence == strength_dependence::conditional_on_radius) return model.lower(radius);
        else return model.lower();
    }
    Real upper() const {
        if constexpr (Strength::dependence == strength_dependence::conditional_on_radius) return model.upper(radius);
        else return model.upper();
    }
    Real mass() const {
        if constexpr (Strength::dependence == strength_dependence::conditional_on_radius) return model.mass(radius);
        else return model.mass();
    }
    Real cdf(const Real& phi) const {
        if constexpr (Strength::dependence == strength_dependence::conditional_on_radius) return model.cdf(phi, radius);
        else return model.cdf(phi);
    }
    Real log_cdf(const Real& phi) const {
        using std::log;
        if constexpr (Strength::dependence != strength_dependence::conditional_on_radius &&
                      has_log_cdf<Strength, Real>::value)
            return model.log_cdf(phi);
        else return log(cdf(phi));
    }
    /// Φ at which H/mass = p: in closed form for the library's models; a
    /// callable's is a root search, which may throw computation_error.
    Real quantile(const Real& p) const {
        if constexpr (Strength::dependence == strength_dependence::conditional_on_radius) return model.quantile(p, radius);
        else return model.quantile(p);
    }
};

/// ln(1 − e^{−(Φ/λ)^m}) without forming (Φ/λ)^m where it underflows (a Weibull
/// scale of 1e300 N puts it at 1e-900): m ln(Φ/λ), minus p/2 to first order.
template <class Real>
Real weibull_log_cdf_of_log_ratio(const Real& shape, const Real& log_ratio) {
    using std::exp;
    using std::log;
    const Real log_p = shape * log_ratio;
    if (log_p < -40) return log_p - exp(log_p) / 2;
    return log(Real(-boost::math::expm1(Real(-exp(log_p)))));
}
template <class Real>
Real weibull_log_cdf(const Real& shape, const Real& scale, const Real& phi) {
    using std::log;
    if (!(phi > 0)) return -std::numeric_limits<Real>::infinity();
    if (!(boost::math::isfinite)(phi)) return Real(0);
    const Real ratio = phi / scale;
    const bool normal = ratio >= safe_log_threshold<Real>() && (boost::math::isfinite)(ratio);
    return weibull_log_cdf_of_log_ratio(shape, normal ? Real(log(ratio)) : Real(log(phi) - log(scale)));
}
/// The same at Φ = x F̄, with ln x + ln F̄ where the product is not a normal number.
template <class Real>
Real weibull_log_cdf_of(const Real& shape, const Real& scale, const Real& x, const Real& mean_force) {
    using std::log;
    const Real phi = x * mean_force;
    if (phi >= safe_log_threshold<Real>() || !(x > 0) || !(boost::math::isfinite)(phi))
        return weibull_log_cdf(shape, scale, phi);
    return weibull_log_cdf_of_log_ratio(shape, Real(log(x) + log(mean_force) - log(scale)));
}

/// The plain Weibull: its cdf as the model gives it, and its logarithm exactly.
template <class Real>
struct strength_at<weibull_strength<Real>, Real> : strength_cdf_forms<strength_at<weibull_strength<Real>, Real>, Real> {
    using W = working_precision_t<Real>;
    const weibull_strength<Real>& model;
    Real radius;
    strength_at(const weibull_strength<Real>& m, const Real& r) : model(m), radius(r) {}
    Real lower() const { return Real(0); }
    Real upper() const { return std::numeric_limits<Real>::infinity(); }
    Real mass() const { return Real(1); }
    Real quantile(const Real& p) const { return model.quantile(p); }
    Real cdf(const Real& phi) const { return model.cdf(phi); }
    Real log_cdf(const Real& phi) const {
        return Real(weibull_log_cdf(W(model.shape()), W(model.scale()), W(phi)));
    }
    Real log_cdf_of(const Real& x, const Real& mean_force) const {
        return Real(weibull_log_cdf_of(W(model.shape()), W(model.scale()), W(x), W(mean_force)));
    }
    /// H(x F̄) with the product formed in the working precision, as the model forms
    /// the rest (for a subnormal F̄ the product in double keeps a few bits only).
    Real cdf_of(const Real& x, const Real& mean_force) const {
        return Real(weibull_cdf(W(model.shape()), W(model.scale()), W(W(x) * W(mean_force))));
    }
};

/// Uniform strengths: ln((Φ − lo)/(hi − lo)) as a difference of logarithms
/// (on [0, DBL_MAX] the quotient is subnormal).
template <class Real>
struct strength_at<uniform_strength<Real>, Real> : strength_cdf_forms<strength_at<uniform_strength<Real>, Real>, Real> {
    const uniform_strength<Real>& model;
    Real radius;
    strength_at(const uniform_strength<Real>& m, const Real& r) : model(m), radius(r) {}
    Real lower() const { return model.lower(); }
    Real upper() const { return model.upper(); }
    Real mass() const { return Real(1); }
    Real cdf(const Real& phi) const { return model.cdf(phi); }
    Real log_cdf(const Real& phi) const {
        using std::log;
        if (!(phi > model.lower())) return -std::numeric_limits<Real>::infinity();
        if (!(phi < model.upper())) return Real(0);
        return log(Real(phi - model.lower())) - log(Real(model.upper() - model.lower()));
    }
};

/// Eq. 3 and every power law: k ∫_lo^Φ t^a dt; for a = −1/2 (Eq. 3) the
/// difference of square roots as 2k(Φ − lo)/(√Φ + √lo), free of cancellation.
template <class Real>
struct strength_at<power_law_strength<Real>, Real> : strength_cdf_forms<strength_at<power_law_strength<Real>, Real>, Real> {
    const power_law_strength<Real>& model;
    Real radius, lo, hi, total, root_lo;
    bool root;
    strength_at(const power_law_strength<Real>& m, const Real& r)
        : model(m), radius(r), lo(m.lower()), hi(m.upper()), total(m.mass()), root_lo(sqrt_of(m.lower())),
          root(m.exponent() == Real(-0.5)) {}
    Real lower() const { return lo; }
    Real upper() const { return hi; }
    Real mass() const { return total; }
    Real cdf(const Real& phi) const {
        using std::sqrt;
        if (!(phi > lo)) return Real(0);
        if (!(phi < hi)) return total;
        if (root) return 2 * model.k() * (phi - lo) / (sqrt(phi) + root_lo);
        return model.cdf(phi);
    }
    /// H/mass, from the ratios (Φ/Φ_hi)^ν where H itself is below the normal
    /// numbers (a steep power far below 1 N) and the quotient is not:
    /// (Φ_lo/Φ_hi)^ν expm1(ν ln(Φ/Φ_lo)) / (−expm1(−ν ln(Φ_hi/Φ_lo))) for ν > 0.
    Real normalised_cdf_of(const Real& x, const Real& mean_force, const Real& total_mass) const {
        using std::exp;
        const Real phi = x * mean_force;
        const Real value = cdf(phi);
        const Real nu = model.exponent() + 1;
        if (value >= safe_log_threshold<Real>() || !(phi > lo) || !(phi < hi) || !(nu > 0) || !(lo > 0))
            return value / total_mass;
        const Real span = boost::math::log1p(Real((hi - lo) / lo));
        return exp(-nu * span) * boost::math::expm1(Real(nu * boost::math::log1p(Real((phi - lo) / lo)))) /
               -boost::math::expm1(Real(-nu * span));
    }
    /// ln H (the log-space pass, where even H/mass underflows); below the normal
    /// numbers from logarithms, ln(k/ν) + ν ln Φ + ln(−expm1(−ν ln(Φ/Φ_lo))) for
    /// ν = a + 1 > 0 and its mirror for ν < 0, ln k + ln ln(Φ/Φ_lo) for ν = 0,
    /// where the difference of powers keeps a few bits or none.
    Real log_cdf(const Real& phi) const {
        using std::exp;
        using std::log;
        const Real value = cdf(phi);
        if (value >= safe_log_threshold<Real>() || !(phi > lo) || !(phi < hi)) return log(value);
        const Real nu = model.exponent() + 1;
        if (lo == 0) return log(Real(model.k() / nu)) + nu * log(phi);
        // ln(Φ/Φ_lo) > 0 without the cancellation of ln Φ − ln Φ_lo.
        const Real span = boost::math::log1p(Real((phi - lo) / lo));
        if (nu == 0) return log(model.k()) + log(span);
        if (nu > 0) return log(Real(model.k() / nu)) + nu * log(phi) + log(Real(-boost::math::expm1(Real(-nu * span))));
        return log(Real(model.k() / -nu)) + nu * log(lo) + log(Real(-boost::math::expm1(Real(nu * span))));
    }
};

/// The size-scaled Weibull: its scale at this radius once (the model recomputes
/// it, with a power, at every call), then 1 − e^{−(Φ/λ)^m} by expm1.
template <class Real>
struct strength_at<weibull_characteristic_stress_strength<Real>, Real>
    : strength_cdf_forms<strength_at<weibull_characteristic_stress_strength<Real>, Real>, Real> {
    const weibull_characteristic_stress_strength<Real>& model;
    Real radius, scale, shape;
    int integer_shape;  // m when it is a small integer (a product beats pow), else 0
    strength_at(const weibull_characteristic_stress_strength<Real>& m, const Real& r)
        : model(m), radius(r), scale(m.scale(r)), shape(m.shape()), integer_shape(small_integer(m.shape())) {}
    Real lower() const { return Real(0); }
    Real upper() const { return std::numeric_limits<Real>::infinity(); }
    Real mass() const { return Real(1); }
    Real quantile(const Real& p) const { return model.quantile(p, radius); }
    Real cdf(const Real& phi) const {
        using std::pow;
        if (!(phi > 0)) return Real(0);
        const Real z = phi / scale;
        Real power;
        if (integer_shape > 0) {
            power = z;
            for (int k = 1; k < integer_shape; ++k) power *= z;
        } else {
            power = pow(z, shape);
        }
        return -boost::math::expm1(-power);
    }
    Real log_cdf(const Real& phi) const { return weibull_log_cdf(shape, scale, phi); }
    Real log_cdf_of(const Real& x, const Real& mean_force) const {
        return weibull_log_cdf_of(shape, scale, x, mean_force);
    }

private:
    static int small_integer(const Real& m) {
        using std::floor;
        return m >= 1 && m <= 8 && floor(m) == m ? static_cast<int>(m) : 0;
    }
};

/// Whether a Real can be asked for a tolerance below 1e-20: require_tolerance
/// admits down to 4ε, which is 8.9e-16 for double and 4.3e-19 for the 64-bit
/// long double, so only wider types (quad long double, multiprecision) can.
/// digits10 ≤ 18 means ε = radix^(1 − digits) > 1e-19 in any radix (digits
/// counts radix places: cpp_dec_float_50 has 50 decimal ones), so 4ε > 1e-20.
template <class Real>
constexpr bool admits_tolerance_below_1e20() {
    return !std::numeric_limits<Real>::is_specialized || std::numeric_limits<Real>::digits10 > 18;
}

/// The Kronrod order a tolerance needs: 15 points per panel down to 1e-7, 31
/// to 1e-20 (double's floor), 61 beyond (multiprecision references). Measured on
/// the paper's scenes: below 1e-7 the 15-point panels split so often that the
/// 31-point ones cost fewer evaluations. `Tight`, where not 0, is the order
/// below 1e-7 instead, for a caller whose tolerances stay at or above
/// fast_path_tolerance_floor and which measured it cheaper; only the orders
/// chosen are instantiated then (with the general ones beside them, g++ inlined
/// less of Eq. 15's integrand and its points at 1e-4 ran 5 % more instructions).
/// The 61-point order is instantiated only for the types that can reach it
/// (the CLI's object, at double, is 16 % smaller and compiles 12 % faster).
template <unsigned Tight = 0, class Real, class Body>
decltype(auto) with_kronrod_order(const Real& tolerance, Body&& body) {
    if (tolerance >= Real(1e-7)) return body(std::integral_constant<unsigned, 15>{});
    if constexpr (Tight != 0) {
        return body(std::integral_constant<unsigned, Tight>{});
    } else if constexpr (!admits_tolerance_below_1e20<Real>()) {
        return body(std::integral_constant<unsigned, 31>{});
    } else {
        if (tolerance >= Real(1e-20)) return body(std::integral_constant<unsigned, 31>{});
        return body(std::integral_constant<unsigned, 61>{});
    }
}

/// Decay length of a log-integrand at the left end a of a piece [a, b]:
/// 1/(−d ln f/dx) by a difference just inside the piece (the value at a itself
/// may belong to the regime on the other side of a kink), or `fallback` where f
/// does not decay there.
template <class Real, class LogF>
Real decay_length(LogF&& log_f, const Real& a, const Real& b, const Real& fallback) {
    using std::abs;
    Real step = Real(1e-4) * (1 + abs(a));
    if (b - a < 8 * step) step = (b - a) / 8;
    const Real here = log_f(Real(a + step));
    const Real there = log_f(Real(a + 2 * step));
    const Real slope = (here - there) / step;
    if (!(slope > 0) || !(boost::math::isfinite)(slope)) return fallback;
    return 1 / slope;
}

/// Adds the panels of [a, b] graded from a: the first `first` wide, each next
/// `growth` times wider, as an integrand decaying from a wants. Stops early when
/// `remainder(x)` (a bound on the integral beyond x, or a negative value when
/// none is known) is below the tolerance's share; returns that bound then, else −1.
template <class Panels, class F, class Real, class Remainder>
Real add_graded(Panels& panels, F& f, const Real& a, const Real& b, const Real& first, const Real& offset,
                const Real& tolerance, Remainder&& remainder) {
    const Real growth = 4;
    Real x = a, width = first;
    while (x < b) {
        const Real next = b - x > width ? Real(x + width) : b;
        panels.add(f, x, next);
        x = next;
        width *= growth;
        if (x < b) {
            const Real bound = remainder(x);
            if (bound >= 0 && bound <= tolerance / 8 * (panels.value() + offset)) return bound;
        }
    }
    return Real(-1);
}

/// ln of the scale of the by-parts integrand: S(x_lo), which bounds the integral
/// divided by the strength's mass. Where S is itself a quadrature, the largest of
/// ln g at a few points instead (only the range of the scaled values matters),
/// and S(x_lo) only when g vanishes at all of them.
template <class ForceAt, class Real>
Real integrand_scale(const ForceAt& g, const Real& x_lo, const Real& x_hi, std::size_t& evaluations) {
    if constexpr (ForceAt::cheap_survival) {
        ++evaluations;
        return g.log_survival(x_lo);
    } else {
        const Real inf = std::numeric_limits<Real>::infinity();
        const Real end = x_hi < inf ? x_hi : Real(x_lo + 4);
        Real best = -inf;
        for (int k = 0; k <= 4; ++k) {
            const Real v = g.log_pdf(Real(x_lo + (end - x_lo) * k / 4));
            if (v > best) best = v;
        }
        evaluations += 5;
        if (best > -inf) return best;
        ++evaluations;
        return g.log_survival(x_lo);
    }
}

/// The relative rounding error of an integral whose integrand is e^{ln g − shift}
/// with ln g summed from terms of size `magnitude`: each node's value is off by
/// ε(magnitude + |shift|) relative, a few ε more from H and the sum.
template <class Real>
Real integrand_rounding(const Real& magnitude, const Real& shift) {
    using std::abs;
    const Real s = (boost::math::isfinite)(shift) ? Real(abs(shift)) : Real(0);
    return 2 * boost::math::tools::epsilon<Real>() * (8 + magnitude + s);
}

/// Below this fraction of its scale S(x_lo) a by-parts integral is redone in log
/// space: within ~1e60 of underflow (double: 1e-246) the values at the nodes may
/// be subnormal or zero.
template <class Real>
Real deep_integral_threshold() {
    using std::exp;
    using std::log;
    static const Real threshold = exp(Real(0.8) * log(boost::math::tools::min_value<Real>()));
    return threshold;
}

/// The largest ln g(x) + ln H(xF̄) over points spreading from x_lo by steps
/// growing 1.5 times from the force's decay length, until the force's survival
/// beyond is 60 e-folds below it or x_hi is reached: the scale of the log-space
/// integrand, which only has to be within a few hundred e-folds of its peak.
template <class ForceAt, class StrengthAt, class LogG, class Real>
Real log_space_scale(const ForceAt& g, const StrengthAt& h, LogG& log_g, const Real& x_lo, const Real& x_hi,
                     const Real& f_break, const Real& mean_force, std::size_t& evaluations) {
    const Real inf = std::numeric_limits<Real>::infinity();
    Real best = -inf;
    auto visit = [&](const Real& x) {
        const Real v = log_g(x) + h.log_cdf_of(x, mean_force);
        if (v > best) best = v;
    };
    if (x_hi < inf) visit(x_hi);
    if (f_break < x_hi) visit(f_break);
    using std::abs;
    // Where g rises from x_lo (no decay length), steps from a 64th of the scale of
    // one, as the panels take it, not of the whole span: from x_lo = 1 to 1e6 the
    // first step of 15625 passed over a peak of g·H at x = 8 (K9).
    const Real span = x_hi - x_lo < 1 + x_lo ? Real(x_hi - x_lo) : Real(1 + x_lo);
    Real step = decay_length(log_g, x_lo, x_hi, Real(span / 64));
    // Steps that move x at all (a decay length below an ulp of x_lo would not).
    const Real least = 64 * boost::math::tools::epsilon<Real>() * abs(x_lo);
    if (step < least) step = least;
    Real x = x_lo;
    for (int k = 0; k < 200 && x < x_hi; ++k) {
        x += step;
        step *= Real(1.5);
        if (!(x < x_hi)) break;
        visit(x);
        if (best > -inf) {
            Real beyond;
            if constexpr (ForceAt::cheap_survival) {
                ++evaluations;
                beyond = g.log_survival(x);
            } else {
                beyond = log_g(x) + log_of(step);
            }
            if (beyond < best - 60) break;
        }
    }
    return best;
}

/// Where the strength's cdf H(xF̄) rises from 1e-3 to 1 − 1e-3 within less
/// than the force's first panel from x_lo (strong forces, F̄ far above the
/// strengths, or a narrow strength), panels graded by the force alone would
/// step over the rise: all their nodes see H at 0 or 1, K and G agree, and the
/// integral is wrong with a tiny estimate (found by fuzz_scene_curve: an
/// exponential force with a lognormal strength of median 2 N at F̄ = 3297 N gave
/// P = 1 − 1e-12 for 1 − 6.6e-4). There the quantiles at 1e-3, ½ and 1 − 1e-3,
/// over F̄, are added to `cuts` (kept sorted) and half their spread is returned
/// as a cap of every piece's first panel, whose ×4 grading then reaches the
/// force's scale; elsewhere infinity. Only for a strength unbounded above: a
/// bounded strength's range [x_lo, x_hi] is its own scale (and a model bounded
/// by its construction is not asked at all). The 1 − 1e-3
/// quantile is found first and the others only where it lies within the first
/// panel: a callable's quantile is a root search (about 30 calls of its cdf),
/// and where that search fails the force's grading is kept.
template <class StrengthAt, class Real, class FirstWidth>
Real strength_cuts(const StrengthAt& h, const Real& mean_force, const Real& x_lo, const Real& x_hi,
                   FirstWidth&& force_first_width, std::array<Real, 6>& cuts, std::size_t& count) {
    const Real inf = std::numeric_limits<Real>::infinity();
    if constexpr (bounded_above_by_construction<std::decay_t<decltype(h.model)>>::value) {
        return inf;
    } else {
        if (x_hi < inf) return inf;
        auto quantile = [&](const Real& p) -> Real {
            try {
                return h.quantile(p);
            } catch (const computation_error&) {
                return std::numeric_limits<Real>::quiet_NaN();
            }
        };
        const Real q = Real(1e-3);
        const Real high = quantile(Real(1 - q)) / mean_force;
        const Real first_end = cuts[1] > x_lo ? cuts[1] : x_hi;
        if (!(high > x_lo && high < inf && high - x_lo < force_first_width(x_lo, first_end))) return inf;
        const Real low = quantile(q) / mean_force, middle = quantile(Real(0.5)) / mean_force;
        if (!(high > low && low >= x_lo && middle >= low && middle <= high)) return inf;
        for (const Real& c : {low, middle, high})
            if (c > x_lo && c < x_hi) cuts[count++] = c;
        std::sort(cuts.begin(), cuts.begin() + static_cast<std::ptrdiff_t>(count));
        return (high - low) / 2;
    }
}

/// ∫ h(Φ) S(Φ/F̄ | I) dΦ, integrated by parts into ∫ g(x | I) H(x F̄) dx over
/// x ∈ [Φ_lo/F̄, Φ_hi/F̄] plus mass·S(Φ_hi/F̄ | I): the pdf g and the strength cdf H
/// are cheaper than the survival and the quantile the direct form needs, and H
/// stays bounded where the strength pdf has endpoint singularities. The integrand
/// is scaled by mass·S(x_lo), an upper bound of the integral, so it stays in range
/// where P underflows. Kinks (the force's regime break) split the range; pieces
/// are graded from their left end by the force's decay length, and the range is
/// cut where mass·(S(x) − S(x_hi)), which bounds the rest, is negligible.
template <unsigned N, bool LogSpace = false, class Real, class ForceAt, class StrengthAt>
log_integral<Real> strength_integral_with(const ForceAt& g, const StrengthAt& h, const Real& mean_force,
                                          const Real& tolerance) {
    using std::exp;
    using std::log;
    log_integral<Real> out;
    const Real inf = std::numeric_limits<Real>::infinity();
    const Real x_lo = h.lower() / mean_force;
    const Real x_hi = h.upper() / mean_force;
    const Real mass = h.mass();
    const Real log_mass = log(mass);
    out.within_domain = x_lo >= g.domain_lower();
    std::size_t evaluations = 0;
    constexpr bool direct = has_direct_pdf<ForceAt, Real>::value && !LogSpace;
    auto log_g = [&](const Real& x) { ++evaluations; return g.log_pdf(x); };
    Real f_break = g.break_point();
    if (!(f_break > x_lo && f_break < x_hi)) f_break = x_hi;
    Real shift;
    if constexpr (LogSpace) {
        shift = log_space_scale(g, h, log_g, x_lo, x_hi, f_break, mean_force, evaluations) - log_mass;
        // The end term S(x_hi) may dominate the sum: scale by it when it is larger.
        if constexpr (ForceAt::cheap_survival) {
            if (x_hi < inf && shift > -inf) {
                ++evaluations;
                const Real log_tail = g.log_survival(x_hi);
                if (log_tail > shift) shift = log_tail;
            }
        }
    } else {
        shift = integrand_scale(g, x_lo, x_hi, evaluations);
    }
    if (shift == -inf) {
        out.evaluations = evaluations;
        return out;
    }
    const Real inverse_scale = direct ? Real(exp(-shift)) : Real(0);
    auto f = [&](const Real& x) {
        ++evaluations;
        if constexpr (LogSpace) {
            const Real v = g.log_pdf(x) + h.log_cdf_of(x, mean_force) - log_mass;
            return v == -inf ? Real(0) : Real(exp(v - shift));
        } else {
            const Real cdf = h.normalised_cdf_of(x, mean_force, mass);
            if constexpr (direct) {
                return g.pdf(x) * inverse_scale * cdf;
            } else {
                return scaled_pdf(g, x, shift) * cdf;
            }
        }
    };
    // The end term mass·S(x_hi), scaled like the integrand: closed form, or for a
    // user pdf a quadrature whose error joins the total, taken after the panels.
    Real tail = 0, tail_error = 0;
    if constexpr (!has_direct_pdf<ForceAt, Real>::value) {
        if (x_hi < inf) {
            tail = exp(g.log_survival(x_hi) - shift);
            ++evaluations;
        }
    }
    Real remainder_at = 0;
    auto remainder = [&](const Real& x) -> Real {
        if (!ForceAt::cheap_survival && x_hi < inf) return Real(-1);
        ++evaluations;
        remainder_at = x;
        const Real rest = exp(g.log_survival(x) - shift) - tail;
        return rest > 0 ? rest : Real(0);
    };
    panel_set<Real, N> panels;
    // Where g does not decay from a (it rises to a peak further on), panels from
    // the scale of one, not the whole span (Φ_hi/F̄ may be 1e306).
    auto first_span = [](const Real& a, const Real& b) { return b - a < 1 + a ? Real(b - a) : Real(1 + a); };
    auto force_first_width = [&](const Real& a, const Real& b) {
        return Real(Real(N == 15 ? 4 : 8) * decay_length(log_g, a, b, first_span(a, b)));
    };
    std::array<Real, 6> cuts{x_lo, f_break, x_hi};
    std::size_t cut_count = 3;
    const Real strength_width = strength_cuts(h, mean_force, x_lo, x_hi, force_first_width, cuts, cut_count);
    Real truncation = 0, truncated = 0, magnitude = 0;
    for (std::size_t k = 0; k + 1 < cut_count; ++k) {
        const Real a = cuts[k], b = cuts[k + 1];
        if (!(b > a)) continue;
        const Real first = std::min(force_first_width(a, b), strength_width);
        if (k == 0) {
            const Real span = first_span(a, b);
            const Real end = first < span ? Real(a + first) : Real(a + span);
            magnitude = std::max(g.log_term_magnitude(a), g.log_term_magnitude(end));
        }
        const Real bound = add_graded(panels, f, a, b, first, tail, tolerance, remainder);
        if (bound >= 0) {
            // The part beyond the cut lies between H(x)·bound and the bound (H rises
            // and is at most 1): its lower end is added and the rest is the error.
            // Dropped whole, a part where H is already 1 made the error equal to
            // its estimate, and any quadrature error tipped it over.
            ++evaluations;
            const Real rise = h.normalised_cdf_of(remainder_at, mean_force, mass);
            truncated = rise > 0 ? Real(rise * bound) : Real(0);
            truncation = bound - truncated;
            break;
        }
    }
    // Bisecting below the integrand's own rounding cannot lower |K − G|, only the
    // rounding's noise, and would go on to the last panel (a fuzzed scene at
    // ln P = −2.6e5, where ε|ln P| is 1e-10, took 4000 evaluations per strength
    // integral at 1e-12): the target is the larger of the two, and the rounding
    // is reported either way.
    const Real rounding = integrand_rounding(magnitude, shift);
    panels.refine(f, std::max(tolerance, rounding), Real(tail + truncated), Real(truncation + tail_error));
    if constexpr (has_direct_pdf<ForceAt, Real>::value) {
        // A user pdf's tail ∫_{x_hi}^∞ g is an exp–sinh quadrature, needed only to
        // tol/8 of the whole sum, not of itself (deep in the tail it is e^{−600} of
        // the panels): first at 1e-3 of itself, again at what the sum asks where
        // its reported error is above that share.
        if (x_hi < inf) {
            auto take_tail = [&](const Real& relative_tolerance) {
                const auto t = g.tail(x_hi, relative_tolerance);
                evaluations += t.evaluations;
                tail = tail_error = 0;
                if (t.value > 0) {
                    tail = LogSpace ? Real(exp(log(t.value) - shift)) : Real(t.value * inverse_scale);
                    tail_error = tail * (t.abs_error / t.value);
                }
            };
            const Real share = tolerance / 8;
            const Real first_tolerance = Real(1e-3) > share ? Real(1e-3) : share;
            take_tail(first_tolerance);
            const Real total = panels.value() + truncated + tail;
            if (tail_error > share * total && first_tolerance > share) {
                const Real needed = tail > 0 ? Real(share * total / tail) : share;
                take_tail(needed < share ? share : needed < first_tolerance ? needed : share);
            }
        }
    }
    const Real sum = panels.value() + truncated + tail;
    out.evaluations = evaluations;
    if constexpr (LogSpace) {
        // The sampled scale missed the peak by hundreds of e-folds: no result.
        if (!(boost::math::isfinite)(sum)) return out;
    } else {
        // Far below the scale S(x_lo) (only the weakest grains can crush, and H(xF̄)
        // is tiny or zero at every node): again with ln H, scaled by the integrand's
        // own largest value; kept where it found more than the plain sum.
        if (!(sum >= deep_integral_threshold<Real>())) {
            auto again = strength_integral_with<N, true>(g, h, mean_force, tolerance);
            again.evaluations += evaluations;
            const Real plain = sum > 0 ? Real(shift + log_mass + log(sum)) : -inf;
            // The plain sum carries the rounding of node values near or below the
            // smallest normal numbers, which its |K − G| cannot see (0 where the few
            // bits left agree: a fuzzed scene at P = 1e-314 fed such zeros and noise
            // to its size integral, which refined to its last panel). So the log-space
            // pass is taken unless it found markedly less, the sign that its
            // sampled scale missed part of the integrand.
            if (again.log_value > -inf && !(again.log_value < plain - Real(1e-3))) return again;
            out.evaluations = again.evaluations;
        }
    }
    if (!(sum > 0)) return out;
    out.log_value = shift + log_mass + log(sum);
    out.value = scaled_value(shift, Real(mass * sum));
    out.rel_error = (panels.error() + truncation + tail_error) / sum;
    out.rounding = rounding;
    return out;
}

/// The size model at the quadrature nodes. The generic one forwards to the
/// model, checks included.
template <class Size, class Real>
struct size_at {
    const Size& model;
    explicit size_at(const Size& m) : model(m) {}
    Real radius(const Real& index) const { return model.radius(index); }
    Real pdf(const Real& index) const { return model.pdf(index); }
};

/// Uniform radii: R affine in I and k = 1. The nodes lie in [0, 1] by
/// construction, so the model's argument checks, a good part of the cost of a
/// node of Eq. 15, are left out.
template <class Real>
struct size_at<uniform_radius<Real>, Real> {
    Real r_min, width;
    explicit size_at(const uniform_radius<Real>& m) : r_min(m.radius_min()), width(m.radius_max() - m.radius_min()) {}
    Real radius(const Real& index) const { return r_min + index * width; }
    Real pdf(const Real&) const { return Real(1); }
};

/// Φ(R) of a deterministic strength; 4σR² for the characteristic stress
/// without the model's check of R (a node's radius is positive by construction).
template <class Strength, class Real>
Real deterministic_strength(const Strength& strength, const Real& radius) {
    if constexpr (std::is_same_v<Strength, characteristic_stress_strength<Real>>)
        return 4 * strength.sigma() * radius * radius;
    else
        return strength.strength(radius);
}

/// Cuts of the size integral: at most this many interior radius indices.
template <class Real>
struct index_cuts {
    // Left unfilled: only the first `count` are read, and filling all 16 was 22
    // of the thousand instructions of a closed-form point of Eq. 15.
    std::array<Real, 16> at;
    std::size_t count = 0;
    void push(const Real& c) {
        if (c > 0 && c < 1 && count < at.size()) at[count++] = c;
    }
    /// By insertion: there are a few cuts (Eq. 15 has at most two), where
    /// std::sort's set-up outweighs the sorting.
    void sort_unique() {
        for (std::size_t k = 1; k < count; ++k)
            for (std::size_t j = k; j > 0 && at[j] < at[j - 1]; --j) std::swap(at[j], at[j - 1]);
        count = static_cast<std::size_t>(std::unique(at.begin(), at.begin() + count) - at.begin());
    }
    /// The ends of the pieces, k = 0 … count + 1: 0, the cuts, 1.
    Real piece_end(std::size_t k) const { return k == 0 ? Real(0) : k <= count ? at[k - 1] : Real(1); }
    /// Calls `piece(a, b)` for each non-empty piece [a, b] of [0, 1] between the
    /// (sorted) cuts, in order, until it returns false; whether all were visited.
    template <class F>
    bool for_each_piece(F&& piece) const {
        for (std::size_t k = 0; k <= count; ++k) {
            const Real a = piece_end(k), b = piece_end(k + 1);
            if (b > a && !piece(a, b)) return false;
        }
        return true;
    }
};

/// Adds the real roots of a I² + b I + c in (0, 1), by the form of the quadratic
/// formula that does not cancel (q = −(b + sign(b)√D)/2, roots q/a and c/q).
template <class Real>
void add_quadratic_roots(index_cuts<Real>& cuts, const Real& a, const Real& b, const Real& c) {
    using std::sqrt;
    const Real discriminant = b * b - 4 * a * c;
    if (!(discriminant >= 0)) return;
    const Real q = -(b + (b < 0 ? -sqrt(discriminant) : sqrt(discriminant))) / 2;
    if (a != 0) cuts.push(q / a);
    if (q != 0) cuts.push(c / q);
}

/// Eq. 11 with a characteristic stress and uniform radii: Φ(R(I))/F̄ and u are
/// quadratics in the radius index, so the regime crossings are roots of a
/// quadratic and the exponential regime's pieces are erfc differences.
template <class Force, class Strength, class Size, class Real>
constexpr bool two_regime_quadratic_in_index = std::is_same_v<Force, two_regime_force<Real>> &&
                                               std::is_same_v<Strength, characteristic_stress_strength<Real>> &&
                                               std::is_same_v<Size, uniform_radius<Real>>;

/// Adds the radius indices in (0, 1) where Φ(R(I))/F̄ crosses the force's regime
/// break. For Eq. 15's models, Φ = 4σR² with R affine in I and a break affine in
/// I, the distance is a quadratic in I whose roots are solved for; otherwise sign
/// changes over a fixed sampling, each polished by TOMS 748.
template <class Real, class Force, class Strength, class Size>
void add_break_crossings(index_cuts<Real>& cuts, const Force& force, const Strength& strength, const Size& size,
                         const Real& mean_force) {
    if constexpr (has_break_point<Force, Real>::value) {
        const size_at<Size, Real> sizes(size);
        auto distance = [&](const Real& index) {
            const Real f_break = force_break_point(force, index);
            return deterministic_strength(strength, sizes.radius(index)) / mean_force - f_break;
        };
        if constexpr (two_regime_quadratic_in_index<Force, Strength, Size, Real>) {
            const Real b0 = force.break_point(Real(0)), b1 = force.break_point(Real(1));
            if (b0 > 0 && b1 > 0) {  // break_point is −1 where f* ≤ 0: affine only when both are real breaks
                add_quadratic_roots(cuts, 4 * strength.sigma() * sizes.width * sizes.width / mean_force,
                                    Real(8 * strength.sigma() * sizes.r_min * sizes.width / mean_force - (b1 - b0)),
                                    Real(4 * strength.sigma() * sizes.r_min * sizes.r_min / mean_force - b0));
                return;
            }
        }
        const int samples = 64;
        Real previous_index = 0;
        Real previous = distance(previous_index);
        for (int k = 1; k <= samples; ++k) {
            const Real index = Real(k) / samples;
            const Real current = distance(index);
            if ((previous < 0) != (current < 0)) {
                std::uintmax_t iterations = 200;
                auto root = boost::math::tools::toms748_solve(
                    distance, previous_index, index, previous, current,
                    boost::math::tools::eps_tolerance<Real>(), iterations);
                cuts.push((root.first + root.second) / 2);
            }
            previous_index = index;
            previous = current;
        }
    } else {
        (void)cuts, (void)force, (void)strength, (void)size, (void)mean_force;
    }
}

/// The least error a result reports for ln P: ε|ln P| or so is the rounding of
/// any ln P (the scale shift carries that absolute error, and model constants
/// such as a normalised d are themselves rounded): measured against 50 digits
/// (tests/unit/test_fast_paths.cpp) up to ~40ε(1 + |ln P|), so 64ε(1 + |ln P|).
template <class Real>
Real log_value_rounding(const Real& log_value) {
    using std::abs;
    const Real size = (boost::math::isfinite)(log_value) ? Real(abs(log_value)) : Real(0);
    return 64 * boost::math::tools::epsilon<Real>() * (1 + size);
}

/// Fills the result from P (0: take e^{ln P}), ln P and the estimated relative error.
template <class Real>
void finish(probability_result<Real>& result, const Real& value, const Real& log_value, const Real& rel_error,
            const Real& rounding_error = Real(0)) {
    using std::exp;
    result.log_value = log_value;
    result.value = value > 0 ? value : Real(exp(log_value));
    // A quadrature can report an error below rounding; ln P is never better than
    // some ε times its own size.
    const Real rounding = log_value_rounding(log_value);
    // The quadrature's estimate, |K − G|, is the error of the embedded Gauss rule
    // and far above that of the Kronrod result it returns once converged: the
    // larger of it and the rounding bounds, not their sum, is what is reported.
    const Real estimate = std::max(rel_error, rounding_error);
    result.rel_error = estimate > rounding ? estimate : rounding;
    result.abs_error = result.rel_error * result.value;
    result.valid = result.within_domain && !(result.value > 1);
}

/// The error of a closed form: rounding of a few special functions whose
/// arguments carry ε-relative errors leaves ln P accurate to about ε|ln P|
/// absolute, which is P's relative error.
template <class Real>
Real closed_form_error(const Real& log_value) {
    return 16 * boost::math::tools::epsilon<Real>() * (1 + (log_value < 0 ? -log_value : log_value));
}

template <class Real>
void require_mean_force(const Real& mean_force) {
    if (!(mean_force > 0) || !(boost::math::isfinite)(mean_force))
        throw_invalid("crush_probability", "mean_force", "must be positive and finite", format_value(mean_force));
}

/// A piece of a size integral integrated by a scene's own method, scaled like
/// the integrand: its value, the relative rounding error of a closed form, and a
/// bound on the absolute truncation error of a quadrature (0 for a closed form);
/// `found` is false where the piece needs the adaptive quadrature.
template <class Real>
struct integrated_piece {
    bool found = false;
    /// Model evaluations made by the piece's method itself (a closed form: one),
    /// beside those of the integrand it was given, which counts its own.
    std::size_t evaluations = 0;
    Real value = 0, rounding = 0, error = 0;
};

/// The hook of scenes without a piece of their own.
template <class Real, class F>
integrated_piece<Real> no_integrated_piece(const Real&, const Real&, const Real&, F&) {
    return {};
}

/// Eq. 15's pieces of the radius index between cuts, with a characteristic
/// stress and uniform radii (docs/theory.md § 4.1–4.2): Φ(R)/F̄ = k (ρ + I)²,
/// k = 4σ(R_max − R_min)²/F̄, ρ = R_min/(R_max − R_min), so u is a quadratic in
/// I and the integrand a function of it in either regime.
///
/// Exponential regime: ln S = ln C + B2 u is a quadratic in J = ρ + I,
/// −P (J − J₀)² + E₀, and its integral an erfc difference:
///   ∫_a^b S dI = C e^{B2 u(a)} (√π / 2√P) [erfcx(A) − e^{−(B² − A²)} erfcx(B)]
/// for A = √P (ρ + a − J₀) ≥ 0 (B likewise at b), mirrored for B ≤ 0, and
/// C e^{E₀} (√π / 2√P) [erf(B) + erf(−A)] across the vertex.
///
/// Gaussian regime, and exponential pieces over which S falls by under one
/// e-fold (where the erfc difference cancels): Gauss–Legendre of an order chosen
/// by its a priori bound (bounded_gauss_legendre.hpp). S is entire in I there,
/// G_w (erfc(z) − erfc(z_b)) + T or C e^{B2 u}, and |S| over a Bernstein ellipse
/// follows from the range of the quadratic u: |e^{B2 u}| = e^{B2 Re u}, and
/// |erfc(z)| ≤ e^{(Im z)²} erfc(Re z) (theory.md (4.6); the rule is exact on the
/// constants).
///
/// The normalised model (ln S(0 | I) subtracted per index) is left to the
/// adaptive quadrature.
///
/// `W` is the type the exponent and the distances are formed in: the working
/// precision where the rounding of an exponent of hundreds would show against
/// the tolerance, Real itself where it cannot (two_regime_in_real_tolerance).
template <class Real, class W = working_precision_t<Real>>
class two_regime_index_piece {
public:
    two_regime_index_piece(const two_regime_force<Real>& force, const characteristic_stress_strength<Real>& strength,
                           const uniform_radius<Real>& size, const Real& mean_force, const Real& tolerance)
        : terms_(force.terms()), tolerance_(tolerance) {
        const W width = W(size.radius_max()) - W(size.radius_min());
        const W k = 4 * W(strength.sigma()) * width * width / W(mean_force);
        rho_ = W(size.radius_min()) / width;
        curvature_ = -W(terms_.B2) * W(terms_.cos_theta) * k;
        slope_ = W(terms_.B2) * W(terms_.sin_theta);
        vertex_ = slope_ / (2 * curvature_);
        usable_ = !force.is_normalised() && terms_.log_tail_factor > -std::numeric_limits<Real>::infinity() &&
                  (boost::math::isnormal)(static_cast<Real>(curvature_)) &&
                  (boost::math::isfinite)(static_cast<Real>(vertex_)) && (boost::math::isfinite)(static_cast<Real>(k));
        k_ = k;
        u_curvature_ = static_cast<Real>(k * W(terms_.cos_theta));
    }

    template <class F>
    integrated_piece<Real> operator()(const Real& a, const Real& b, const Real& shift, F& f) const {
        if (!usable_ || !(boost::math::isfinite)(shift)) return {};
        // The regime holds over the whole piece when it holds at its middle: the
        // cuts are where it changes.
        const W u_middle = u_at(Real((a + b) / 2));
        const bool exponential = u_middle >= W(terms_.u_break);
        if (exponential) {
            const integrated_piece<Real> closed = closed_exponential(a, b, shift);
            if (closed.found) return closed;
        }
        return bounded_quadrature(a, b, shift, static_cast<Real>(u_middle), exponential, f);
    }

    /// The whole size integral ∫_0^1 S dI where every piece between `cuts` has a
    /// method above, at the integrand's own scale: S is at most the mass, about
    /// one, below the break, and a closed form in log space above it, so no end
    /// values are needed to scale it, as the generic composition takes them.
    /// `log_value` is −∞ where a piece has no method or a value leaves the normal
    /// numbers (the caller then takes the scaled composition); `evaluations`
    /// counts the closed forms and nodes spent, up to where it gave up.
    log_integral<Real> integrate_unscaled(const index_cuts<Real>& cuts) const {
        using std::log;
        log_integral<Real> out;
        auto unscaled = [&](const Real& index) {
            ++out.evaluations;
            return survival_at(index);
        };
        Real sum = 0, error = 0, rounding = integrand_rounding(Real(0), Real(0));
        const bool every_piece = cuts.for_each_piece([&](const Real& a, const Real& b) {
            const integrated_piece<Real> piece = (*this)(a, b, Real(0), unscaled);
            out.evaluations += piece.evaluations;
            if (!piece.found) return false;
            sum += piece.value;
            error += piece.error;
            rounding = std::max(rounding, piece.rounding);
            return true;
        });
        if (!every_piece || !(sum >= safe_log_threshold<Real>()) || !(boost::math::isfinite)(sum)) return out;
        out.value = sum;
        out.log_value = log(sum);
        out.rel_error = error / sum;
        out.rounding = rounding;
        return out;
    }

private:
    /// S(x(I) | I) itself, of u(I) = K (ρ + I)² + I sin θ, the nodes' integrand at
    /// the integrand's own scale: the generic one's radius, Φ(R)/F̄ and rebinding
    /// to the index are not needed for u. In Real, as the generic integrand forms
    /// it: in long double the paper's grid took 7 % (1e-4) to 15 % (1e-12) more
    /// time, for a largest error of 3.2e-16 instead of 4.6e-16.
    Real survival_at(const Real& index) const {
        using std::exp;
        const Real j = static_cast<Real>(rho_) + index;
        const Real u = u_curvature_ * j * j + index * terms_.sin_theta;
        if (u < terms_.u_break && terms_.one_erfc) return terms_.one_erfc_survival(u);
        return exp(terms_.log_survival(u));
    }

    /// u at radius index I, formed in W: x = k (ρ + I)².
    W u_at(const Real& index) const {
        const W j = rho_ + W(index);
        return k_ * j * j * W(terms_.cos_theta) + W(index) * W(terms_.sin_theta);
    }

    integrated_piece<Real> closed_exponential(const Real& a, const Real& b, const Real& shift) const {
        using std::abs;
        using std::exp;
        using std::sqrt;
        integrated_piece<Real> out;
        const W root = sqrt(curvature_);
        const W from_a = rho_ + W(a) - vertex_, from_b = rho_ + W(b) - vertex_;
        const Real half_root_pi_over_root = static_cast<Real>(W(boost::math::constants::root_pi<Real>()) / (2 * root));
        Real bracket;
        W exponent;
        if (from_a >= 0 || from_b <= 0) {
            // On one side of the vertex: from the end nearer to it, where S is largest.
            const bool rising_side = from_b <= 0;
            const W near = rising_side ? -from_b : from_a, far = rising_side ? -from_a : from_b;
            exponent = W(terms_.B2) * u_at(rising_side ? b : a);
            const W drop = curvature_ * (far - near) * (far + near);
            // Over under one e-fold the bracket would cancel.
            if (!(drop >= 1)) return out;
            bracket = scaled_erfc_of_root<Real>(W(curvature_ * near * near));
            // erfcx falls on the positive axis: the far end is below e^{−drop} of the near one.
            if (drop < 38)
                bracket -= exp(static_cast<Real>(-drop)) * scaled_erfc_of_root<Real>(W(curvature_ * far * far));
        } else {
            exponent = slope_ * slope_ / (4 * curvature_) - slope_ * rho_;
            bracket = static_cast<Real>(boost::math::erf(static_cast<Real>(root * from_b)) +
                                        boost::math::erf(static_cast<Real>(-root * from_a)));
        }
        // e^{argument} from the argument rounded to Real, its rounding taken back to
        // first order: unscaled (integrate_unscaled) the argument reaches hundreds,
        // and its rounding alone would cost ε|argument| relative. With W = Real
        // there is nothing to take back, and that is the cost accepted at loose
        // tolerances (two_regime_in_real_tolerance).
        const W argument = W(terms_.log_tail_factor) + exponent - W(shift);
        const Real rounded_argument = static_cast<Real>(argument);
        const Real value = static_cast<Real>(exp(rounded_argument)) *
                           (1 + static_cast<Real>(argument - W(rounded_argument))) * half_root_pi_over_root * bracket;
        if (!(value >= safe_log_threshold<Real>()) || !(boost::math::isfinite)(value)) return out;
        out.found = true;
        out.evaluations = 1;
        out.value = value;
        // The exponential's argument carries ε of its terms; erfcx and erf a few ε.
        out.rounding = 4 * boost::math::tools::epsilon<Real>() *
                       (8 + abs(terms_.log_tail_factor) + static_cast<Real>(abs(exponent)) + abs(shift));
        return out;
    }

    /// The order is chosen against a lower bound of the piece's integral, (b − a)
    /// times S where u is largest (an end: u is convex in I), or T, the least S of
    /// the Gaussian regime. `u_middle`: u at (a + b)/2; the caller keeps b > a.
    template <class F>
    integrated_piece<Real> bounded_quadrature(const Real& a, const Real& b, const Real& shift, const Real& u_middle,
                                              bool exponential, F& f) const {
        using std::log;
        integrated_piece<Real> out;
        // u(m + h t) = c0 + c1 t + c2 t², from u = K J² + I sin θ, J = ρ + I, K = k cos θ.
        const Real middle = (a + b) / 2, half = (b - a) / 2;
        const Real j0 = static_cast<Real>(rho_ + W(middle));
        const Real c0 = u_middle, c1 = half * (2 * u_curvature_ * j0 + terms_.sin_theta),
                   c2 = u_curvature_ * half * half;
        Real log_least;
        if (exponential) {
            const Real u_largest = c0 + (c1 < 0 ? -c1 : c1) + c2;
            log_least = terms_.log_tail_factor + terms_.B2 * u_largest - shift;
        } else {
            log_least = terms_.log_tail_mass - shift;
        }
        // Both the target and the bound carry the factor h, which cancels from the
        // order: it is left out of both, and the bound multiplied by it at the end.
        // ln τ is taken once per point, and only by points that reach a quadrature.
        if (!(log_tolerance_ == log_tolerance_)) log_tolerance_ = log(tolerance_);
        const Real log_target = log_tolerance_ + boost::math::constants::ln_two<Real>() + log_least;
        if (!(log_target > -std::numeric_limits<Real>::infinity())) return out;
        const auto log_sup = [&](const bernstein_ellipse<Real>& e) -> Real {
            const Real least_u = least_real_part(c0, c1, c2, e);
            if (exponential) return terms_.log_tail_factor + terms_.B2 * least_u - shift;
            const Real x = (least_u - terms_.mu) * terms_.inverse_width;
            const Real y = largest_imaginary_part(c1, c2, e) * terms_.inverse_width;
            // |erfc(x + iy)| ≤ e^{y²} erfc(x), and erfc(x) ≤ e^{−x²} on x ≥ 0, ≤ 2 below.
            const Real log_erfc_part = x >= 0 ? Real(y * y - x * x) : Real(y * y + boost::math::constants::ln_two<Real>());
            return terms_.log_gauss_weight + log_erfc_part - shift;
        };
        const gauss_legendre_choice<Real> choice = choose_gauss_legendre_order(Real(0), log_target, log_sup);
        if (choice.order == 0) return out;
        out.value = gauss_legendre(choice.order, f, a, b);
        if (!(out.value > 0) || !(boost::math::isfinite)(out.value)) return {};
        using std::exp;
        out.found = true;
        out.error = half * exp(choice.log_bound);
        return out;
    }

    const two_regime_terms<Real>& terms_;
    bool usable_ = false;
    W rho_ = 0, k_ = 0, curvature_ = 1, slope_ = 0, vertex_ = 0;
    Real u_curvature_ = 0;  // K = k cos θ, u's coefficient of J²
    Real tolerance_;
    mutable Real log_tolerance_ = std::numeric_limits<Real>::quiet_NaN();
};

/// ∫ exp(log_f) over [0, 1] split at `cuts`, for the size integrals: scaled by
/// the larger end value (the integrands here peak at an end: a survival falling
/// with size, or rising), each piece graded from its left end by the
/// integrand's decay length.
template <unsigned N, class Real, class LogF, class ScaledF, class PieceHook>
log_integral<Real> integrate_over_index_with(LogF&& log_f, ScaledF&& scaled_f, const index_cuts<Real>& cuts,
                                             const Real& tolerance, PieceHook&& integrate_piece) {
    using std::exp;
    using std::log;
    const Real inf = std::numeric_limits<Real>::infinity();
    log_integral<Real> out;
    const Real left = log_f(Real(0)), right = log_f(Real(1));
    Real shift = left > right ? left : right;
    if (shift == -inf) {
        // Both ends vanish (every grain's f in an empty regime, or Φ/F̄ = ∞ for a
        // tiny F̄): the scale comes from the cuts and interior points, and where
        // the integrand vanishes at all of them P is 0, not e^{−∞ − (−∞)}.
        for (std::size_t k = 0; k < cuts.count; ++k) shift = std::max(shift, Real(log_f(cuts.at[k])));
        for (int k = 1; k < 16; ++k) shift = std::max(shift, Real(log_f(Real(Real(k) / 16))));
        if (shift == -inf) return out;
    }
    const Real scale = exp(-shift);
    const Real inverse_scale = scale >= safe_log_threshold<Real>() && (boost::math::isfinite)(scale) ? scale : Real(0);
    auto f = [&](const Real& x) { return scaled_f(x, shift, inverse_scale); };
    panel_set<Real, N> panels;
    auto no_bound = [](const Real&) { return Real(-1); };
    Real piece_sum = 0, piece_rounding = 0, piece_error = 0;
    cuts.for_each_piece([&](const Real& a, const Real& b) {
        const integrated_piece<Real> piece = integrate_piece(a, b, shift, f);
        if (piece.found) {
            piece_sum += piece.value;
            piece_rounding = std::max(piece_rounding, piece.rounding);
            piece_error += piece.error;
        } else {
            // Over the whole range the ends fall by under 8 e-folds: one panel, no
            // grading, and no difference quotient to pay for (for Eq. 13 each
            // evaluation here is a strength integral).
            const bool flat = cuts.count == 0 && left - right < 8 && right - left < 8;
            const Real first = flat ? Real(1) : Real(N == 7 ? 2 : N == 15 ? 4 : 8) * decay_length(log_f, a, b, Real(b - a));
            add_graded(panels, f, a, b, first, Real(0), tolerance, no_bound);
        }
        return true;
    });
    // As in the strength integral: no bisection below the rounding of e^{ln f − shift}.
    const Real rounding = integrand_rounding(Real(0), shift);
    panels.refine(f, std::max(tolerance, rounding), piece_sum, piece_error);
    const Real sum = panels.value() + piece_sum;
    if (!(sum > 0)) return out;
    out.log_value = shift + log(sum);
    out.value = scaled_value(shift, sum);
    out.rel_error = (panels.error() + piece_error) / sum;
    out.rounding = std::max(rounding, piece_rounding);
    return out;
}

template <class Real, class ForceAt, class StrengthAt>
log_integral<Real> strength_integral(const ForceAt& g, const StrengthAt& h, const Real& mean_force,
                                     const Real& tolerance) {
    return with_kronrod_order(tolerance, [&](auto n) {
        return strength_integral_with<decltype(n)::value>(g, h, mean_force, tolerance);
    });
}

/// `scaled_f(x, shift, inverse_scale)` is e^{log_f(x) − shift}, formed directly
/// where the integrand can skip the logarithm (inverse_scale: e^{−shift}, or 0
/// where that is not a normal number). `integrate_piece(a, b, shift, f)`
/// integrates a piece between cuts by the scene's own method where it has one
/// (integrated_piece::found), f being the scaled integrand.
/// `TightOrder`: with_kronrod_order's `Tight`.
template <unsigned TightOrder = 0, class Real, class LogF, class ScaledF, class PieceHook>
log_integral<Real> integrate_over_index(LogF&& log_f, ScaledF&& scaled_f, const index_cuts<Real>& cuts,
                                        const Real& tolerance, PieceHook&& integrate_piece) {
    // The size integrands are smooth between their cuts: at loose tolerances the
    // 7-point rule's estimate |K7 − G3| meets them on one panel per piece.
    if (tolerance >= Real(1e-5))
        return integrate_over_index_with<7>(log_f, scaled_f, cuts, tolerance, integrate_piece);
    return with_kronrod_order<TightOrder>(tolerance, [&](auto n) {
        return integrate_over_index_with<decltype(n)::value>(log_f, scaled_f, cuts, tolerance, integrate_piece);
    });
}

template <class Real, class LogF, class ScaledF>
log_integral<Real> integrate_over_index(LogF&& log_f, ScaledF&& scaled_f, const index_cuts<Real>& cuts,
                                        const Real& tolerance) {
    return integrate_over_index(log_f, scaled_f, cuts, tolerance,
                                [](const Real& a, const Real& b, const Real& shift, auto& f) {
                                    return no_integrated_piece(a, b, shift, f);
                                });
}

template <class Real, class LogF>
log_integral<Real> integrate_over_index(LogF&& log_f, const index_cuts<Real>& cuts, const Real& tolerance) {
    auto scaled = [&](const Real& x, const Real& shift, const Real&) {
        using std::exp;
        const Real v = log_f(x);
        return v == -std::numeric_limits<Real>::infinity() ? Real(0) : Real(exp(v - shift));
    };
    return integrate_over_index(log_f, scaled, cuts, tolerance);
}

/// Scenes whose strength integrals, nested in the size integral, share their
/// nodes above the force's regime break (shared_tail_nest.hpp): Eq. 11's
/// force with a Weibull strength, per size or not.
template <class Force, class Strength>
constexpr bool shares_tail_nodes =
    std::is_same_v<Force, two_regime_force<typename Force::real_type>> &&
    (std::is_same_v<Strength, weibull_characteristic_stress_strength<typename Force::real_type>> ||
     std::is_same_v<Strength, weibull_strength<typename Force::real_type>>);

/// The Weibull scale of Φ [N] at a radius.
template <class Real>
Real weibull_scale_at(const weibull_characteristic_stress_strength<Real>& strength, const Real& radius) {
    return strength.scale(radius);
}
template <class Real>
Real weibull_scale_at(const weibull_strength<Real>& strength, const Real&) {
    return strength.scale();
}

/// Above this Weibull shape the shared-node path is not taken: the cdf is then
/// nearly a step, at x = λ(R)/F̄, which moves with the radius, and where it falls
/// inside a wide shared panel both Kronrod and Gauss rules can miss it alike
/// (seen at shape 38: an error 1.15 times its estimate at 1e-6, against random
/// scenes; the adaptive nest, which refines each radius on its own, held there).
template <class Real>
Real shared_tail_shape_ceiling() {
    return Real(10);
}

/// Below this requested tolerance the fast paths inside the generic composition
/// (Eq. 13's shared nodes, Eq. 15's closed-form pieces) are not taken: the
/// 50-digit references of the tests and benchmarks (1e-14 and tighter) stay
/// those of the adaptive quadrature, an algorithm independent of them.
template <class Real>
Real fast_path_tolerance_floor() {
    return Real(1e-13);
}

/// At and above this requested tolerance Eq. 15's pieces form their exponents
/// and distances in Real rather than the working precision: their rounding,
/// ε|argument| relative, is then under 1.7e-13 where a closed form is taken
/// unscaled (|argument| ≤ 745), within the rounding reported and far below the
/// tolerance, while long double's x87 arithmetic was a third of a point's time
/// on the paper's grid (docs/performance.md).
template <class Real>
Real two_regime_in_real_tolerance() {
    return Real(1e-10);
}

/// Eq. 13 with Eq. 11's force and a Weibull strength: the size integral over
/// strength integrals whose nodes above the break are formed once
/// (shared_tail_nodes) and evaluated at every radius index by one Weibull cdf
/// each. A radius index whose estimate misses its share of the tolerance is
/// integrated by the adaptive path instead, so the estimate stays that of
/// converged integrals. Returns false, with `result` untouched and the
/// evaluations spent added to `evaluations`, where a value leaves the range of
/// normal numbers or the strength's rise is too narrow for the fixed nodes:
/// the adaptive nest then takes the point.
template <unsigned NBelow, unsigned N, unsigned NOuter, class Force, class Strength, class Size, class Real>
bool shared_tail_probability(const scene<Force, Strength, Size>& sc, const size_at<Size, Real>& size,
                             const index_cuts<Real>& cuts, const Real& mean_force, const Real& tolerance,
                             probability_result<Real>& result, std::size_t& evaluations) {
    using std::abs;
    using std::log;
    const auto& terms = sc.force.terms();
    const Real inner_tolerance = tolerance / 4;
    const Real beta = -terms.B2 * terms.cos_theta;
    const Real shape = sc.strength.shape();
    // The shared nodes end where the remainder's error is a millionth of the
    // tolerance (a ten-thousandth at the loosest, where the longer range costs a
    // third more nodes), or 8ε, at either end of the size range (checked again at
    // every index): extending them costs a wider last panel, rarely more nodes,
    // and the truncation would otherwise be most of the true error (measured on
    // the paper's scene: 1.7e-13 at 1e-9 with 1/256 of it, 4.5e-16 now). They are
    // bisected until their estimate is an eighth of the tolerance at three radius
    // indices (below).
    const Real share = std::max(Real(inner_tolerance / (inner_tolerance >= Real(1e-5) ? 10000 : 1000000)),
                                Real(8 * boost::math::tools::epsilon<Real>()));
    Real end = 0;
    auto cdf_at = [&](const Real& index) {
        return weibull_cdf_in_force<Real>(mean_force, weibull_scale_at(sc.strength, size.radius(index)), shape);
    };
    auto tail_start = [&](const Real& index) {
        const Real b = sc.force.break_point(index);
        return b > 0 ? b : Real(0);
    };
    // Where the Weibull cdf rises (from 1e-3 to 1 − 1e-3) within a quarter of the
    // panel that would hold it, the fixed nodes can step over the rise and agree
    // on a wrong value (found by fuzz_scene_curve: shape 1, radii to 0.4 m, at
    // F̄ = 522 N, an error a hundred times its estimate): the adaptive nest,
    // whose strength integrals cut at the quantiles (strength_cuts), takes the
    // point. λ(R) and the break are monotone in I, so the ends decide.
    const std::array<Real, 2> ends{Real(0), Real(1)};
    const std::array<weibull_cdf_in_force<Real>, 2> end_cdfs{cdf_at(ends[0]), cdf_at(ends[1])};
    {
        using std::pow;
        const Real low = pow(-boost::math::log1p(Real(-1e-3)), 1 / shape), high = pow(-log(Real(1e-3)), 1 / shape);
        for (std::size_t e = 0; e < 2; ++e) {
            // The rise in x is (high − low) λ/F̄, and the cdf's rate is F̄/λ.
            const Real panel = std::max(tail_start(ends[e]), Real(8 / beta));
            if (!(high - low >= panel / 4 * end_cdfs[e].rate)) return false;
        }
    }
    for (std::size_t e = 0; e < 2; ++e)
        end = std::max(end, shared_tail_end(beta, tail_start(ends[e]), end_cdfs[e], shape, share, Real(700 / beta)));
    shared_tail_nodes<Real, N> tail(beta, Real(Real(N == 15 ? 4 : 8) / beta), end);
    // The panels are calibrated at the size integral's outermost nodes and the
    // centre of its middle piece, where its first pass evaluates the integrand
    // anyway: those nodes take the calibration's sums, while no later calibration
    // has split a panel.
    const auto& outer_nodes = kronrod_rule<Real, NOuter>::get().node;  // ascending
    const Real lowest = outer_nodes.front(), highest = outer_nodes.back();
    const std::size_t middle = (cuts.count + 1) / 2;
    const std::array<Real, 3> calibration_index{
        panel_abscissa(cuts.piece_end(0), cuts.piece_end(1), lowest),
        panel_abscissa(cuts.piece_end(middle), cuts.piece_end(middle + 1), Real(0)),
        panel_abscissa(cuts.piece_end(cuts.count), cuts.piece_end(cuts.count + 1), highest)};
    std::array<shared_tail_sums<Real>, 3> calibrated{};
    for (std::size_t c = 0; c < 3; ++c)
        evaluations += calibrate_shared_tail(tail, tail_start(calibration_index[c]), cdf_at(calibration_index[c]),
                                             Real(inner_tolerance / 8), calibrated[c]);
    auto calibrated_at = [&](const Real& index) -> const shared_tail_sums<Real>* {
        for (std::size_t c = 0; c < 3; ++c)
            if (index == calibration_index[c]) return &calibrated[c];
        return nullptr;
    };
    bool within_domain = true, in_range = true;
    Real worst_inner_error = 0, worst_inner_rounding = 0;
    force_at<Force, Real> g(sc.force, Real(0));
    // k(I) times the strength integral at I, itself: every value the path accepts
    // is a normal number, so the size integral needs no scale (and no end values
    // to find one).
    auto integrand = [&](const Real& index) -> Real {
        const Real density = size.pdf(index);
        if (!(density > 0)) return Real(0);
        const Real radius = size.radius(index);
        const Real u0 = index * terms.sin_theta;
        const Real log_norm = sc.force.is_normalised() ? terms.log_survival(u0) : Real(0);
        const weibull_cdf_in_force<Real> cdf(mean_force, weibull_scale_at(sc.strength, radius), shape);
        const auto fast = shared_tail_strength_integral<NBelow>(terms, tail, u0, log_norm, cdf, shape, inner_tolerance,
                                                                calibrated_at(index));
        evaluations += fast.evaluations;
        if (fast.converged) {
            worst_inner_error = std::max(worst_inner_error, Real(fast.error / fast.value));
            return density * fast.value;
        }
        g.rebind(index);
        const strength_at<Strength, Real> h(sc.strength, radius);
        const auto adaptive = strength_integral(g, h, mean_force, inner_tolerance);
        evaluations += adaptive.evaluations;
        within_domain = within_domain && adaptive.within_domain;
        worst_inner_error = std::max(worst_inner_error, adaptive.rel_error);
        worst_inner_rounding = std::max(worst_inner_rounding, adaptive.rounding);
        if (!(adaptive.value >= safe_log_threshold<Real>())) in_range = false;  // only the log-space nest holds it
        return density * adaptive.value;
    };
    panel_set<Real, NOuter> panels;
    cuts.for_each_piece([&](const Real& a, const Real& b) {
        panels.add(integrand, a, b);
        return true;
    });
    panels.refine(integrand, Real(tolerance / 2));
    const Real sum = panels.value();
    if (!in_range || !(sum >= safe_log_threshold<Real>()) || !(boost::math::isfinite)(sum)) return false;
    // Rounding: ln g is summed from ln A2 + B2 u (or ln of the Gaussian's weight
    // and z²/2) and e^{−βt} from βt, over the nodes that carry the integral.
    const Real z_low = (terms.sin_theta < 0 ? terms.sin_theta : Real(0)) - terms.mu;
    const Real z_high = terms.u_break - terms.mu;
    const Real z = std::max(abs(z_low), abs(z_high)) / terms.sigma;
    auto size_of = [](const Real& v) { return (boost::math::isfinite)(v) ? Real(abs(v)) : Real(0); };
    const Real norm = sc.force.is_normalised()
                          ? std::max(size_of(terms.log_survival(Real(0))), size_of(terms.log_survival(terms.sin_theta)))
                          : Real(0);
    const Real magnitude = norm + std::max(size_of(terms.log_a2) +
                                               abs(terms.B2) * (abs(terms.u_break) + abs(terms.sin_theta)) +
                                               beta * tail.end / 4,
                                           Real(size_of(terms.log_gauss) + z * z / 2));
    worst_inner_rounding = std::max(worst_inner_rounding, integrand_rounding(magnitude, Real(0)));
    result.evaluations = evaluations;
    result.within_domain = within_domain;
    finish(result, sum, Real(log(sum)), Real(panels.error() / sum + worst_inner_error),
           Real(integrand_rounding(Real(0), Real(0)) + worst_inner_rounding));
    return true;
}

/// P(F̄) of any scene: the integrals its models leave, each with the Kronrod
/// order its own share of the tolerance wants.
template <class Force, class Strength, class Size, class Real>
probability_result<Real> crush_probability_generic(const scene<Force, Strength, Size>& sc, const Real& mean_force,
                                                const Real& tolerance) {
    using std::log;
    const Real inf = std::numeric_limits<Real>::infinity();
    probability_result<Real> result;
    if constexpr (!needs_size_integral<Force, Strength>) {
        // Eqs. 5/6: one integral over strength; any size model is irrelevant.
        const force_at<Force, Real> g(sc.force, Real(0));
        const strength_at<Strength, Real> h(sc.strength, Real(0));
        const auto inner = strength_integral(g, h, mean_force, tolerance);
        result.evaluations = inner.evaluations;
        result.within_domain = inner.within_domain;
        finish(result, inner.value, inner.log_value, inner.rel_error, inner.rounding);
        return result;
    } else {
        static_assert(!std::is_same_v<Size, no_size_model>,
                      "crushprob: a scene whose force or strength depends on size needs a size model");
        const size_at<Size, Real> size(sc.size);
        index_cuts<Real> cuts;
        for (const Real& b : sc.size.break_points()) cuts.push(b);
        std::size_t evaluations = 0;
        bool within_domain = true;
        force_at<Force, Real> g(sc.force, Real(0));

        if constexpr (Strength::dependence == strength_dependence::deterministic_given_radius) {
            // Eq. 15: the strength integral collapses onto Φ(R).
            add_break_crossings(cuts, sc.force, sc.strength, sc.size, mean_force);
            cuts.sort_unique();
            auto log_integrand = [&](const Real& index) {
                const Real x = deterministic_strength(sc.strength, size.radius(index)) / mean_force;
                g.rebind(index);
                if (x < g.domain_lower()) within_domain = false;
                ++evaluations;
                const Real density = size.pdf(index);
                if (!(density > 0)) return -inf;
                const Real log_s = g.log_survival(x);
                return density == 1 ? log_s : Real(log(density) + log_s);
            };
            auto scaled_integrand = [&](const Real& index, const Real& shift, const Real& inverse_scale) {
                const Real x = deterministic_strength(sc.strength, size.radius(index)) / mean_force;
                g.rebind(index);
                if (x < g.domain_lower()) within_domain = false;
                ++evaluations;
                const Real density = size.pdf(index);
                if (!(density > 0)) return Real(0);
                return density * g.scaled_survival(x, shift, inverse_scale);
            };
            const auto outer = [&] {
                if constexpr (two_regime_quadratic_in_index<Force, Strength, Size, Real>) {
                    const auto through_pieces = [&](const auto& piece) {
                        const auto direct = piece.integrate_unscaled(cuts);
                        evaluations += direct.evaluations;
                        if (direct.log_value > -inf) return direct;
                        // Where a piece is left to the adaptive quadrature (no order of the
                        // bounded rule meets the tolerance), one 21-point panel where the
                        // general choice takes 31.
                        return integrate_over_index<21>(log_integrand, scaled_integrand, cuts, tolerance,
                                                        [&](const Real& a, const Real& b, const Real& shift, auto& f) {
                                                            const auto integrated = piece(a, b, shift, f);
                                                            evaluations += integrated.evaluations;
                                                            return integrated;
                                                        });
                    };
                    if (tolerance >= two_regime_in_real_tolerance<Real>())
                        return through_pieces(two_regime_index_piece<Real, Real>(sc.force, sc.strength, sc.size,
                                                                                mean_force, tolerance));
                    if (tolerance >= fast_path_tolerance_floor<Real>())
                        return through_pieces(
                            two_regime_index_piece<Real>(sc.force, sc.strength, sc.size, mean_force, tolerance));
                }
                return integrate_over_index(log_integrand, scaled_integrand, cuts, tolerance);
            }();
            result.evaluations = evaluations;
            result.within_domain = within_domain;
            finish(result, outer.value, outer.log_value, outer.rel_error, outer.rounding);
            return result;
        } else {
            // Eq. 13: strength integral inside the size integral; the tolerance is
            // shared so that the inner errors, compounded, stay within it.
            cuts.sort_unique();
            if constexpr (shares_tail_nodes<Force, Strength>) {
                if (tolerance >= fast_path_tolerance_floor<Real>() &&
                    sc.strength.shape() <= shared_tail_shape_ceiling<Real>()) {
                    // Kronrod orders <below the break, shared tail nodes, size integral>
                    // by tolerance band, each the cheapest in evaluations on the 30
                    // benchmark points of the paper's scene (docs/performance.md, "Kronrod
                    // orders of Eq. 13's shared-node path"). The size integrand is smooth
                    // in I, so its order is the lowest whose one panel meets the tolerance.
                    const Real inner = tolerance / 4;
                    const bool done =
                        inner >= Real(1e-5)    ? shared_tail_probability<15, 13, 11>(sc, size, cuts, mean_force,
                                                                                    tolerance, result, evaluations)
                        : inner >= Real(1e-7)  ? shared_tail_probability<21, 17, 11>(sc, size, cuts, mean_force,
                                                                                    tolerance, result, evaluations)
                        : tolerance >= Real(1e-9)  ? shared_tail_probability<27, 27, 17>(sc, size, cuts, mean_force,
                                                                                        tolerance, result, evaluations)
                        : tolerance >= Real(1e-11) ? shared_tail_probability<31, 31, 17>(sc, size, cuts, mean_force,
                                                                                        tolerance, result, evaluations)
                                                   : shared_tail_probability<31, 31, 19>(sc, size, cuts, mean_force,
                                                                                        tolerance, result, evaluations);
                    if (done) return result;
                }
            }
            const Real inner_tolerance = tolerance / 4;
            Real worst_inner_error = 0, worst_inner_rounding = 0;
            auto log_integrand = [&](const Real& index) {
                const Real density = size.pdf(index);
                if (!(density > 0)) return -inf;
                g.rebind(index);
                const strength_at<Strength, Real> h(sc.strength, size.radius(index));
                const auto inner = strength_integral(g, h, mean_force, inner_tolerance);
                evaluations += inner.evaluations;
                within_domain = within_domain && inner.within_domain;
                worst_inner_error = std::max(worst_inner_error, inner.rel_error);
                worst_inner_rounding = std::max(worst_inner_rounding, inner.rounding);
                return log(density) + inner.log_value;
            };
            const auto outer = integrate_over_index(log_integrand, cuts, Real(tolerance / 2));
            result.evaluations = evaluations;
            result.within_domain = within_domain;
            finish(result, outer.value, outer.log_value, Real(outer.rel_error + worst_inner_error),
                   Real(outer.rounding + worst_inner_rounding));
            return result;
        }
    }
}

}  // namespace detail

/// P(F̄) for a scene at mean maximum force `mean_force` [N].
///
/// Returns P, ln P (exact where P underflows), the estimated error, the number of
/// model evaluations and validity flags: `within_domain` is false when a model was
/// evaluated outside its domain of validity (an exponential tail below f_min),
/// `valid` is false then and when P exceeds one.
template <class Force, class Strength, class Size, class Real = typename Force::real_type>
probability_result<Real> crush_probability(const scene<Force, Strength, Size>& sc, const Real& mean_force,
                                           const evaluation_options<Real>& options = {}) {
    detail::require_mean_force(mean_force);
    detail::require_tolerance(options.relative_tolerance);
    return detail::crush_probability_generic(sc, mean_force, options.relative_tolerance);
}

/// Eq. 8 in closed form: an exponential tail with a power-law strength k Φ^n on
/// [Φ_lo, Φ_hi] gives, with s = n + 1 and t = βΦ/F̄,
///   P = (kα/β) (F̄/β)^s [Γ(s, t_lo) − Γ(s, t_hi)],
/// an erf difference for Eq. 3 (s = 1/2). No quadrature; for s ≤ 0 (n ≤ −1) the
/// incomplete gamma of negative order is not available and the generic path runs.
template <class Real, class Size>
probability_result<Real> crush_probability(const scene<exponential_tail_force<Real>, power_law_strength<Real>, Size>& sc,
                                           const Real& mean_force, const evaluation_options<Real>& options = {}) {
    using std::log;
    using std::sqrt;
    detail::require_mean_force(mean_force);
    detail::require_tolerance(options.relative_tolerance);
    const auto& force = sc.force;
    const auto& strength = sc.strength;
    const Real order = strength.exponent() + 1;
    if (!(order > 0)) {
        return detail::crush_probability_generic(make_scene(force, strength), mean_force, options.relative_tolerance);
    }
    probability_result<Real> result;
    result.evaluations = 2;
    result.within_domain = strength.lower() / mean_force >= force.domain_lower();
    const Real t_lo = force.beta() * strength.lower() / mean_force;
    const Real t_hi = force.beta() * strength.upper() / mean_force;
    // Bounds so close that Γ(s, t_lo) − Γ(s, t_hi) cancels (t_hi − t_lo lost to the
    // rounding of each t: one ulp apart, nothing is left): the integral itself,
    //   (kα/β) Φ_lo^n e^{−t_lo} ∫_0^w (1 + τ/Φ_lo)^n e^{−βτ/F̄} dτ,  w = Φ_hi − Φ_lo,
    // whose width w is exact, by a fixed Gauss rule: over w ≤ Φ_lo/2 and βw/F̄ ≤ 1/2
    // the integrand is analytic far beyond the interval (the nearest singularity,
    // τ = −Φ_lo, leaves the rule's error below 1e-60).
    const Real width = strength.upper() - strength.lower();
    const Real width_t = force.beta() * width / mean_force;
    if (strength.lower() > 0 && width <= strength.lower() / 2 && width_t <= Real(0.5)) {
        using W = detail::working_precision_t<Real>;
        const Real lo = strength.lower(), n = strength.exponent(), rate = force.beta() / mean_force;
        const Real integral = boost::math::quadrature::gauss<Real, 30>::integrate(
            [&](const Real& tau) {
                using std::exp;
                return Real(exp(n * boost::math::log1p(Real(tau / lo)) - rate * tau));
            },
            Real(0), width);
        const Real t_lo_working = Real(W(force.beta()) * W(lo) / W(mean_force));
        const Real log_value = log(strength.k()) + log(force.alpha()) - log(force.beta()) + n * log(lo) - t_lo_working +
                               log(integral);
        result.evaluations = 30;
        detail::finish(result, Real(0), log_value, detail::closed_form_error(log_value));
        return result;
    }
    // ln(kα/β (F̄/β)^s) as a sum of logarithms: the quotients themselves may leave
    // the range of Real (α = 1e300, β = 1e-300) where their logarithms do not.
    // Formed only off the fast path below: five logarithms are most of its cost.
    const auto log_prefactor = [&] {
        return Real(log(strength.k()) + log(force.alpha()) - log(force.beta()) +
                    order * (log(mean_force) - log(force.beta())));
    };
    Real log_value;
    if (order == Real(0.5)) {
        // Γ(1/2, t) = √π erfc(√t). Where erfc(√t_lo) is a normal number and the
        // upper end takes off at most half of it, the plain difference loses at most
        // one bit, and P is its product with constants: no logarithm of special
        // functions, no incomplete gamma.
        const detail::erfc_of_root<Real> lower_end(force.beta(), strength.lower(), mean_force);
        const Real e_lo = lower_end.value();
        // erfc(√t_hi) / erfc(√t_lo) < e^{−(t_hi − t_lo)} (1 + 1/(2 t_lo)) by the bounds
        // (2/√π) e^{−a²} / (a + √(a² + 2)) < erfc(a) < e^{−a²} / (√π a): for t_lo ≥ 1/2 and
        // t_hi − t_lo ≥ ln 2^p + 4 (p the digits of Real) that is below ε/27, and the
        // upper end, changing nothing, is not evaluated.
        const Real negligible_exponent = std::numeric_limits<Real>::digits * boost::math::constants::ln_two<Real>() + 4;
        const bool upper_end_negligible =
            strength.upper() > strength.lower() && lower_end.t >= Real(0.5) &&
            lower_end.t * (Real(strength.upper() / strength.lower()) - 1) >= negligible_exponent;
        Real e_hi = 0;
        if (!upper_end_negligible) {
            const detail::erfc_of_root<Real> upper_end(force.beta(), strength.upper(), mean_force);
            e_hi = upper_end.value();
        }
        if (e_lo >= detail::safe_log_threshold<Real>() && e_hi <= e_lo / 2) {
            const Real value = strength.k() * force.alpha() * boost::math::constants::root_pi<Real>() *
                               sqrt(Real(mean_force / force.beta())) / force.beta() * (e_lo - e_hi);
            if ((boost::math::isfinite)(value) && value >= detail::safe_log_threshold<Real>()) {
                // P itself, not e^{ln P}: the round trip would cost ε|ln P| relative.
                if (upper_end_negligible) result.evaluations = 1;
                const Real log_p = log(value);
                detail::finish(result, value, log_p, detail::closed_form_error(log_p));
                return result;
            }
            // The product left the range of Real (extreme α or β): its logarithm has not.
            log_value = log_prefactor() + log(boost::math::constants::root_pi<Real>()) + log(e_lo - e_hi);
        } else {
            log_value = log_prefactor() +
                        log(boost::math::constants::root_pi<Real>()) +
                        log_erfc_difference(Real(sqrt(t_lo)), Real(sqrt(t_hi)));
        }
    } else {
        Real log_gamma_difference;
        if (boost::math::gamma_p(order, t_hi) < Real(0.5)) {
            // Both ends in the lower region: γ(s, t_hi) − γ(s, t_lo) loses nothing there.
            const Real lgamma_order = boost::math::lgamma(order);
            log_gamma_difference = log_diff_exp(Real(log(boost::math::gamma_p(order, t_hi)) + lgamma_order),
                                                Real(log(boost::math::gamma_p(order, t_lo)) + lgamma_order));
        } else {
            log_gamma_difference =
                log_diff_exp(log_upper_incomplete_gamma(order, t_lo), log_upper_incomplete_gamma(order, t_hi));
        }
        log_value = log_prefactor() + log_gamma_difference;
    }
    detail::finish(result, Real(0), log_value, detail::closed_form_error(log_value));
    return result;
}

namespace detail {

/// e^y Γ(ν, y) for y ≥ 0: the root form for ν = 1/2, else Boost's incomplete gamma
/// relative to its integrand, Γ(ν, y) e^y y^{1−ν}.
template <class Real>
Real scaled_upper_gamma(const Real& order, const working_precision_t<Real>& y) {
    using std::exp;
    using std::log;
    if (order == Real(0.5)) return boost::math::constants::root_pi<Real>() * scaled_erfc_of_root<Real>(y);
    if (!(y > 0)) return exp(boost::math::lgamma(order));
    const Real z = static_cast<Real>(y);
    return exp(Real(log_upper_incomplete_gamma_ratio(order, z) + (order - 1) * log(z)));
}

/// e^y T(y) = y^ν D(y) + ν r_0 e^y Γ(ν, y), every term positive.
template <class Real>
Real scaled_excess_moment(const excess_moment_polynomial<Real>& moments, const working_precision_t<Real>& y) {
    using std::pow;
    using std::sqrt;
    const Real& order = moments.order();
    const Real z = static_cast<Real>(y);
    const Real power = order == Real(0.5) ? Real(sqrt(z)) : Real(pow(z, order));
    return power * moments.polynomial(y) + moments.gamma_weight() * scaled_upper_gamma<Real>(order, y);
}

/// Largest y at which T(y) is formed as such: e^{−y} and erfc(√y) are normal doubles there.
constexpr int excess_moment_direct_limit = 690;

/// T(y) = e^{−y} y^ν D(y) + ν r_0 Γ(ν, y) itself, for y ≤ excess_moment_direct_limit:
/// no e^y is formed, so one exponential serves the end. For ν = 1/2, Γ(1/2, y) =
/// √π erfc(√y), with the root a rounded to Real and its rounding r = (y − a²)/(2a)
/// taken back by erfc(a + r) = erfc(a) − (2/√π) e^{−a²} r, whose e^{−a²} is e^{−y}
/// to O(ra) relative. For double, erfc(a) = e^{−a²} erfcx(a) = e^{−y} e^{y−a²}
/// erfcx(a) (core/erfcx.hpp), so that e^{−y} serves erfc as well: one exponential
/// per end where erfc took another.
template <class Real>
Real excess_moment(const excess_moment_polynomial<Real>& moments, const working_precision_t<Real>& y,
                   const Real& polynomial) {
    using W = working_precision_t<Real>;
    using std::pow;
    using std::sqrt;
    const Real z = static_cast<Real>(y);
    const Real decay = static_cast<Real>(exp_of_working<Real>(-y));
    const Real& weight = moments.gamma_weight();
    if (moments.order() == Real(0.5)) {
        const Real a = sqrt(z);
        if constexpr (std::is_same_v<Real, double>) {
            // y − a², |y − a²| ≤ ε y: e^{y−a²} = 1 + (y − a²) to ε² y².
            const double gap = square_root_gap(y, a);
            const double root_rest = a > 0 ? gap / (2 * a) : 0.0;
            return decay * (a * polynomial - 2 * weight * root_rest +
                            weight * boost::math::constants::root_pi<double>() * (1 + gap) * erfcx_nonnegative(a));
        }
        const W square = W(a) * W(a);
        const Real root_rest =
            a > 0 ? Real(static_cast<Real>((y - square) - square_rounding(W(a), square)) / (2 * a)) : Real(0);
        return decay * (a * polynomial - 2 * weight * root_rest) +
               weight * boost::math::constants::root_pi<Real>() * fast_erfc(a);
    }
    // Γ(ν, z) through its logarithm: for large ν it leaves Real (Boost would throw),
    // and the caller then takes the scaled form.
    using std::exp;
    return decay * pow(z, moments.order()) * polynomial +
           weight * exp(log_upper_incomplete_gamma(moments.order(), z));
}

/// Eq. 7 in closed form (docs/theory.md, section 2.1): Eq. 1 with an integer b and
/// a power-law strength k Φ^{ν−1} on [Φ_lo, Φ_hi], ν > 0, give, with y = cΦ/F̄,
///   P = (k/ν) F̄^ν e^{−d} c^{−ν−1} [T(y_lo) − T(y_hi)].
/// False (and the result untouched) where it does not serve: b not an integer in
/// [0, 63], ν ≤ 0, coefficients out of range, or T(y_hi) more than half of T(y_lo),
/// where the difference would lose more than a bit; the caller integrates then.
template <class Real>
bool power_exponential_closed_form(const power_exponential_force<Real>& force, const power_law_strength<Real>& strength,
                                   const Real& mean_force, probability_result<Real>& result) {
    using std::log;
    using std::pow;
    using std::sqrt;
    const Real order = strength.exponent() + 1;
    if (!(order > 0)) return false;
    if (order != Real(0.5)) {
        // Other orders form their coefficients here, b multiply-adds, and take Γ(ν, y)
        // from Boost, whose errors (overflow or non-convergence far out, ν of 1e300)
        // hand the point to the quadrature rather than to the caller.
        const excess_moment_polynomial<Real> moments(force.a(), force.b(), force.c(), force.d(), order);
        if (!moments.serves()) return false;
        try {
            return power_exponential_closed_form(moments, strength, mean_force, result);
        } catch (const std::exception&) {
            result = probability_result<Real>{};
            return false;
        }
    }
    return force.root_excess_moment().serves() &&
           power_exponential_closed_form(force.root_excess_moment(), strength, mean_force, result);
}

template <class Real>
bool power_exponential_closed_form(const excess_moment_polynomial<Real>& moments, const power_law_strength<Real>& strength,
                                   const Real& mean_force, probability_result<Real>& result) {
    using W = working_precision_t<Real>;
    using std::log;
    using std::pow;
    using std::sqrt;
    const Real order = strength.exponent() + 1;

    const W fbar(mean_force), rate = W(moments.rate()) / fbar;
    const W lower(strength.lower()), upper(strength.upper());
    const W y_lo = rate * lower, y_hi = rate * upper, width = rate * (upper - lower);
    // T(y_hi)/T(y_lo) ≤ e^{−(y_hi − y_lo)} ρ^m with ρ = Φ_hi/Φ_lo, m = max(ν + b − 1, 0):
    // D has positive coefficients and degree b − 1, and e^y Γ(ν, y) = ∫_0^∞ (y+u)^{ν−1} e^{−u} du
    // grows at most as ρ^{ν−1}. With ln ρ ≤ (ρ − 1)/√ρ, the upper end is not evaluated
    // where that bound is below ε/27 (e^{−4}/2 of ε).
    bool upper_end_negligible = false;
    if (strength.lower() > 0) {
        const Real ratio = strength.upper() / strength.lower();
        const Real power = std::max(Real(order + moments.power() - 1), Real(0));
        const Real negligible_exponent = std::numeric_limits<Real>::digits * boost::math::constants::ln_two<Real>() + 4;
        upper_end_negligible = width >= W(negligible_exponent + power * (ratio - 1) / sqrt(ratio));
    }
    // P = (k/ν) F̄^ν scale e^{−shift} (bracket): T itself where both ends allow it
    // (shift 0), else e^{y} T(y) at both ends relative to the lower (shift y_lo).
    Real bracket = 0;
    bool shifted = true;
    if (y_lo <= excess_moment_direct_limit && (upper_end_negligible || y_hi <= excess_moment_direct_limit)) {
        Real t_lo, t_hi = 0;
        if (upper_end_negligible) {
            t_lo = excess_moment(moments, y_lo, moments.polynomial(y_lo));
        } else {
            const auto polynomials = moments.template polynomial_at<2>({y_lo, y_hi});
            t_lo = excess_moment(moments, y_lo, polynomials[0]);
            t_hi = excess_moment(moments, y_hi, polynomials[1]);
        }
        if (t_lo >= boost::math::tools::min_value<Real>() && (boost::math::isfinite)(t_lo) && t_hi <= t_lo / 2) {
            bracket = t_lo - t_hi;
            shifted = false;
        }
    }
    if (shifted) {
        const Real at_lo = scaled_excess_moment(moments, y_lo);
        if (!(boost::math::isfinite)(at_lo) && upper_end_negligible) {
            // y^ν D(y) beyond Real (y = cΦ/F̄ of 1e33 at F̄ = 1e-30 N): ln P, with ln D
            // from the polynomial in 1/y.
            const Real z = static_cast<Real>(y_lo);
            const Real log_power = order * log(z) + moments.log_polynomial(z);
            const Real log_gamma = log(moments.gamma_weight()) + log(scaled_upper_gamma<Real>(order, y_lo));
            const Real log_value = static_cast<Real>(W(log(strength.k() / order)) + W(order) * log(fbar) +
                                                     log(moments.scale()) + W(log_sum_exp(log_power, log_gamma)) - y_lo);
            if (!(boost::math::isfinite)(log_value)) return false;
            result.evaluations = 1;
            result.within_domain = true;
            finish(result, Real(0), log_value, Real(3 * closed_form_error(log_value)));
            return true;
        }
        Real at_hi = 0;
        if (!upper_end_negligible)
            at_hi = scaled_excess_moment(moments, y_hi) * static_cast<Real>(exp_of_working<Real>(-width));
        if (!(at_lo > 0) || !(boost::math::isfinite)(at_lo) || !(at_hi <= at_lo / 2)) return false;
        bracket = at_lo - at_hi;
    }

    const Real order_ratio = strength.k() / order;
    const W fbar_power = order == Real(0.5) ? W(sqrt(mean_force)) : W(pow(fbar, W(order)));
    const W value = W(order_ratio) * fbar_power * moments.scale() * W(bracket) *
                    (shifted ? exp_of_working<Real>(-y_lo) : W(1));
    Real log_value;
    Real direct = 0;
    if ((boost::math::isfinite)(value) && value >= W(safe_log_threshold<Real>()) &&
        value <= W(boost::math::tools::max_value<Real>())) {
        direct = static_cast<Real>(value);
        log_value = log(direct);
    } else {
        log_value = static_cast<Real>(W(log(order_ratio)) + log(fbar_power) + log(moments.scale()) + W(log(bracket)) - (shifted ? y_lo : W(0)));
    }
    if (!(boost::math::isfinite)(log_value)) return false;
    result.evaluations = upper_end_negligible ? 1 : 2;
    result.within_domain = true;
    // The difference may triple the ends' rounding (T(y_hi) ≤ T(y_lo)/2).
    finish(result, direct, log_value, Real(3 * closed_form_error(log_value)));
    return true;
}

}  // namespace detail

/// Eq. 7 (Eq. 1 with a power-law strength) in closed form where the power b is an
/// integer of at most 63 and the strength exponent above −1 (detail::power_exponential_closed_form),
/// with no quadrature; elsewhere, and where the closed form's difference would
/// cancel, the generic composition.
template <class Real, class Size>
probability_result<Real> crush_probability(const scene<power_exponential_force<Real>, power_law_strength<Real>, Size>& sc,
                                           const Real& mean_force, const evaluation_options<Real>& options = {}) {
    detail::require_mean_force(mean_force);
    detail::require_tolerance(options.relative_tolerance);
    probability_result<Real> result;
    if (detail::power_exponential_closed_form(sc.force, sc.strength, mean_force, result)) return result;
    return detail::crush_probability_generic(make_scene(sc.force, sc.strength), mean_force, options.relative_tolerance);
}

/// P(F̄) over a grid of mean forces.
template <class Real>
struct probability_curve {
    /// \var value
    /// P(F̄) at each point, 0 where it underflows (probability_result::value).

    /// \var log_value
    /// ln P at each point, exact where value underflows (probability_result::log_value).

    /// \var abs_error
    /// Estimated absolute error of value at each point (probability_result::abs_error).

    /// \var rel_error
    /// Estimated relative error of value at each point, the absolute error of
    /// log_value (probability_result::rel_error): meaningful where value underflows.

    /// The mean forces F̄ [N] of the points, as given.
    Eigen::Array<Real, Eigen::Dynamic, 1> mean_force, value, log_value, abs_error, rel_error;
    /// Number of model evaluations each point cost.
    std::vector<std::size_t> evaluations;
    /// Whether each point is valid (probability_result::valid: every model inside
    /// its domain and P ≤ 1).
    std::vector<bool> valid;
};

namespace detail {

/// The curve's arrays at the size of `mean_forces` (storage kept where it fits), its mean forces copied.
template <class Real>
void size_curve(const Eigen::Array<Real, Eigen::Dynamic, 1>& mean_forces, probability_curve<Real>& curve) {
    const Eigen::Index n = mean_forces.size();
    curve.mean_force = mean_forces;
    curve.value.resize(n);
    curve.log_value.resize(n);
    curve.abs_error.resize(n);
    curve.rel_error.resize(n);
    curve.evaluations.resize(static_cast<std::size_t>(n));
    curve.valid.resize(static_cast<std::size_t>(n));
}

/// One point's result as the curve's k-th.
template <class Real>
void store_point(const probability_result<Real>& r, Eigen::Index k, probability_curve<Real>& curve) {
    curve.value[k] = r.value;
    curve.log_value[k] = r.log_value;
    curve.abs_error[k] = r.abs_error;
    curve.rel_error[k] = r.rel_error;
    curve.evaluations[static_cast<std::size_t>(k)] = r.evaluations;
    curve.valid[static_cast<std::size_t>(k)] = r.valid;
}

}  // namespace detail

/// P at every mean force of `mean_forces` [N], into `curve`, whose arrays keep
/// their storage when they already have the size: a caller computing many
/// curves pays for no allocation (nor the first-touch page faults of fresh
/// memory, about 15 ns per point of a 10⁵-point curve of Eq. 8) after the first.
template <class Scene, class Real = typename Scene::real_type>
void crush_probability_curve(const Scene& sc, const Eigen::Array<Real, Eigen::Dynamic, 1>& mean_forces,
                             probability_curve<Real>& curve, const evaluation_options<Real>& options = {}) {
    detail::size_curve(mean_forces, curve);
    for (Eigen::Index k = 0; k < mean_forces.size(); ++k)
        detail::store_point(crush_probability(sc, Real(mean_forces[k]), options), k, curve);
}

/// P at every mean force of `mean_forces` [N].
template <class Scene, class Real = typename Scene::real_type>
probability_curve<Real> crush_probability_curve(const Scene& sc, const Eigen::Array<Real, Eigen::Dynamic, 1>& mean_forces,
                                                const evaluation_options<Real>& options = {}) {
    probability_curve<Real> curve;
    crush_probability_curve(sc, mean_forces, curve, options);
    return curve;
}

/// The mean force F̄ [N] at which P(F̄) reaches `target` ∈ (0, 1), found by
/// bracketing ln P − ln target in ln F̄ (P is non-decreasing in F̄) and TOMS 748.
/// Throws computation_error when no F̄ in [1e-6, 1e12] N reaches the target
/// (a target above the scene's largest P, which is the mass of its force model).
template <class Scene, class Real = typename Scene::real_type>
Real mean_force_at_probability(const Scene& sc, const Real& target, const evaluation_options<Real>& options = {}) {
    using std::exp;
    using std::log;
    if (!(target > 0 && target < 1))
        detail::throw_invalid("mean_force_at_probability", "target", "must lie in (0, 1)", detail::format_value(target));
    const Real log_target = log(target);
    auto distance = [&](const Real& log_force) { return crush_probability(sc, Real(exp(log_force)), options).log_value - log_target; };
    Real lo = 0, hi = 0;  // ln F̄ = 0 is 1 N
    Real f_lo = distance(lo), f_hi = f_lo;
    const Real step = log(Real(4));
    const Real lowest = log(Real(1e-6)), highest = log(Real(1e12));
    if (f_lo > 0) {
        while (f_lo > 0) {
            hi = lo;
            f_hi = f_lo;
            lo -= step;
            if (lo < lowest) throw computation_error("crushprob: mean_force_at_probability: P exceeds the target " +
                                                      detail::format_value(target) + " even at 1e-6 N");
            f_lo = distance(lo);
        }
    } else {
        while (f_hi < 0) {
            lo = hi;
            f_lo = f_hi;
            hi += step;
            if (hi > highest) throw computation_error("crushprob: mean_force_at_probability: P stays below the target " +
                                                       detail::format_value(target) + " up to 1e12 N");
            f_hi = distance(hi);
        }
    }
    std::uintmax_t iterations = 200;
    const int bits = std::numeric_limits<Real>::digits - 4;
    auto root = boost::math::tools::toms748_solve(distance, lo, hi, f_lo, f_hi, boost::math::tools::eps_tolerance<Real>(bits),
                                                  iterations);
    return exp((root.first + root.second) / 2);
}

/// The onset of crushing: the mean force [N] at which the expected number of
/// crushed grains among `grains` reaches one, N · P(F̄) = 1.
template <class Scene, class Real = typename Scene::real_type>
Real onset_mean_force(const Scene& sc, const Real& grains, const evaluation_options<Real>& options = {}) {
    if (!(grains > 1) || !(boost::math::isfinite)(grains))
        detail::throw_invalid("onset_mean_force", "grains", "must be finite and above one", detail::format_value(grains));
    return mean_force_at_probability(sc, Real(1 / grains), options);
}

}  // namespace crushprob

#endif
