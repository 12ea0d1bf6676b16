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

#include <crushprob/core/error.hpp>
#include <crushprob/core/quadrature.hpp>
#include <crushprob/core/result.hpp>
#include <crushprob/core/special_functions.hpp>
#include <crushprob/force/exponential_tail.hpp>
#include <crushprob/strength/dependence.hpp>
#include <crushprob/strength/power_law.hpp>

#include <boost/math/special_functions/gamma.hpp>
#include <boost/math/tools/roots.hpp>

#include <Eigen/Core>

#include <algorithm>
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
    using real_type = typename Force::real_type;
    Force force;
    Strength strength;
    Size size;
};

template <class Force, class Strength>
scene<Force, Strength> make_scene(Force force, Strength strength) {
    return {std::move(force), std::move(strength), no_size_model{}};
}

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
    Real rel_error = 0;
    std::size_t evaluations = 0;
    bool within_domain = true;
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

/// Strength accessors that pass the radius only to size-conditional models.
template <class Strength, class Real>
struct strength_at {
    const Strength& model;
    Real radius;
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
    Real quantile(const Real& p) const {
        if constexpr (Strength::dependence == strength_dependence::conditional_on_radius) return model.quantile(p, radius);
        else return model.quantile(p);
    }
};

/// Sums the pieces of a split tanh–sinh integral of exp(log_f − shift) over [a, b].
template <class Real, class LogIntegrand>
log_integral<Real> integrate_log_pieces(LogIntegrand&& log_f, std::vector<Real> cuts, const Real& shift,
                                        const Real& tolerance) {
    using std::exp;
    using std::log;
    std::sort(cuts.begin(), cuts.end());
    cuts.erase(std::unique(cuts.begin(), cuts.end()), cuts.end());
    Real sum = 0;
    Real error = 0;
    log_integral<Real> out;
    for (std::size_t k = 0; k + 1 < cuts.size(); ++k) {
        const Real a = cuts[k];
        const Real b = cuts[k + 1];
        auto piece = integrate_tanh_sinh<Real>(
            [&](const Real& x) {
                const Real value = log_f(x < a ? a : (x > b ? b : x));
                return exp(value - shift);
            },
            a, b, tolerance);
        sum += piece.value;
        error += piece.abs_error;
        out.evaluations += piece.evaluations;
    }
    out.log_value = sum > 0 ? shift + log(sum) : -std::numeric_limits<Real>::infinity();
    out.rel_error = sum > 0 ? error / sum : Real(0);
    return out;
}

/// ∫ h(Φ) S(Φ/F̄ | I) dΦ over the strength support, integrated in the strength's
/// probability variable u = H(Φ)/mass, where the integrand S(Q(u)/F̄) is bounded
/// by one and free of the strength pdf's endpoint singularities.
template <class Real, class Force, class Strength>
log_integral<Real> strength_integral(const Force& force, const strength_at<Strength, Real>& strength,
                                     const Real& mean_force, const Real& radius_index, const Real& tolerance) {
    const Real lower = strength.lower();
    const Real upper = strength.upper();
    const Real log_survival_at_lower = force_log_survival(force, Real(lower / mean_force), radius_index);
    log_integral<Real> out;
    out.within_domain = lower / mean_force >= force.domain_lower();
    if (log_survival_at_lower == -std::numeric_limits<Real>::infinity()) return out;
    const Real mass = strength.mass();
    std::vector<Real> cuts{Real(0), Real(1)};
    const Real break_force = force_break_point(force, radius_index) * mean_force;
    if (break_force > lower && break_force < upper) cuts.push_back(strength.cdf(break_force) / mass);
    auto log_integrand = [&](const Real& u) {
        const Real phi = u <= 0 ? lower : (u >= 1 ? upper : strength.quantile(u));
        if (!(boost::math::isfinite)(phi)) return -std::numeric_limits<Real>::infinity();
        return force_log_survival(force, Real(phi / mean_force), radius_index);
    };
    auto integral = integrate_log_pieces<Real>(log_integrand, cuts, log_survival_at_lower, tolerance);
    using std::log;
    integral.log_value += log(mass);
    integral.within_domain = out.within_domain;
    integral.evaluations += 1;
    return integral;
}

/// Radius indices in (0, 1) where Φ(R(I))/F̄ crosses the force's regime break.
template <class Real, class Force, class Strength, class Size>
std::vector<Real> deterministic_break_crossings(const Force& force, const Strength& strength, const Size& size,
                                                const Real& mean_force) {
    std::vector<Real> crossings;
    if constexpr (has_break_point<Force, Real>::value) {
        auto distance = [&](const Real& index) {
            const Real f_break = force_break_point(force, index);
            return strength.strength(size.radius(index)) / mean_force - f_break;
        };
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
                crossings.push_back((root.first + root.second) / 2);
            }
            previous_index = index;
            previous = current;
        }
    }
    return crossings;
}

template <class Real>
void finish(probability_result<Real>& result, const Real& log_value, const Real& rel_error) {
    using std::exp;
    result.log_value = log_value;
    result.value = exp(log_value);
    // A quadrature whose last two levels agree reports zero; rounding is never below a few ε.
    const Real rounding = 8 * boost::math::tools::epsilon<Real>();
    result.rel_error = rel_error > rounding ? rel_error : rounding;
    result.abs_error = result.rel_error * result.value;
    result.valid = result.within_domain && !(result.value > 1);
}

template <class Real>
void require_mean_force(const Real& mean_force) {
    if (!(mean_force > 0) || !(boost::math::isfinite)(mean_force))
        throw_invalid("crush_probability", "mean_force", "must be positive and finite", format_value(mean_force));
}

/// The largest of log_f over the ends, the cuts and a few interior points: the
/// shift that keeps exp(log_f − shift) within range for integrands without a
/// narrow interior peak.
template <class Real, class LogIntegrand>
Real log_scale(LogIntegrand&& log_f, const std::vector<Real>& cuts) {
    Real best = -std::numeric_limits<Real>::infinity();
    for (const Real& c : cuts) best = std::max(best, Real(log_f(c)));
    for (int k = 1; k < 16; ++k) best = std::max(best, Real(log_f(Real(k) / 16)));
    return best;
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
    using std::log;
    detail::require_mean_force(mean_force);
    detail::require_tolerance(options.relative_tolerance);
    probability_result<Real> result;
    constexpr bool has_size = !std::is_same_v<Size, no_size_model>;

    if constexpr (!detail::needs_size_integral<Force, Strength>) {
        // Eqs. 5/6: one integral over strength; any size model is irrelevant.
        const detail::strength_at<Strength, Real> strength{sc.strength, Real(0)};
        auto inner = detail::strength_integral(sc.force, strength, mean_force, Real(0), options.relative_tolerance);
        result.evaluations = inner.evaluations;
        result.within_domain = inner.within_domain;
        detail::finish(result, inner.log_value, inner.rel_error);
        return result;
    } else {
        static_assert(has_size, "crushprob: a scene whose force or strength depends on size needs a size model");
        const Size& size = sc.size;
        std::vector<Real> cuts{Real(0), Real(1)};
        for (const Real& b : size.break_points()) cuts.push_back(b);
        std::size_t evaluations = 0;
        bool within_domain = true;
        Real worst_inner_error = 0;

        if constexpr (Strength::dependence == strength_dependence::deterministic_given_radius) {
            // Eq. 15: the strength integral collapses onto Φ(R).
            for (const Real& c : detail::deterministic_break_crossings(sc.force, sc.strength, size, mean_force))
                cuts.push_back(c);
            auto log_integrand = [&](const Real& index) {
                const Real x = sc.strength.strength(size.radius(index)) / mean_force;
                if (x < sc.force.domain_lower()) within_domain = false;
                ++evaluations;
                const Real density = size.pdf(index);
                if (!(density > 0)) return -std::numeric_limits<Real>::infinity();
                return log(density) + detail::force_log_survival(sc.force, x, index);
            };
            const Real shift = detail::log_scale<Real>(log_integrand, cuts);
            auto outer = detail::integrate_log_pieces<Real>(log_integrand, cuts, shift, options.relative_tolerance);
            result.evaluations = evaluations;
            result.within_domain = within_domain;
            detail::finish(result, outer.log_value, outer.rel_error);
            return result;
        } else {
            // Eq. 13: strength integral inside the size integral.
            const Real inner_tolerance = options.relative_tolerance / 4;
            auto log_integrand = [&](const Real& index) {
                const Real density = size.pdf(index);
                if (!(density > 0)) return -std::numeric_limits<Real>::infinity();
                const detail::strength_at<Strength, Real> strength{sc.strength, size.radius(index)};
                auto inner = detail::strength_integral(sc.force, strength, mean_force, index, inner_tolerance);
                evaluations += inner.evaluations;
                within_domain = within_domain && inner.within_domain;
                worst_inner_error = std::max(worst_inner_error, inner.rel_error);
                return log(density) + inner.log_value;
            };
            const Real shift = detail::log_scale<Real>(log_integrand, cuts);
            auto outer = detail::integrate_log_pieces<Real>(log_integrand, cuts, shift,
                                                            Real(options.relative_tolerance / 2));
            result.evaluations = evaluations;
            result.within_domain = within_domain;
            detail::finish(result, outer.log_value, Real(outer.rel_error + worst_inner_error));
            return result;
        }
    }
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
    detail::require_mean_force(mean_force);
    detail::require_tolerance(options.relative_tolerance);
    const auto& force = sc.force;
    const auto& strength = sc.strength;
    const Real order = strength.exponent() + 1;
    if (!(order > 0)) {
        auto generic = make_scene(force, strength);
        return crush_probability<exponential_tail_force<Real>, power_law_strength<Real>, no_size_model, Real>(
            generic, mean_force, options);
    }
    probability_result<Real> result;
    const Real t_lo = force.beta() * strength.lower() / mean_force;
    const Real t_hi = force.beta() * strength.upper() / mean_force;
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
    const Real log_value = log(strength.k() * force.alpha() / force.beta()) +
                           order * log(mean_force / force.beta()) + log_gamma_difference;
    result.evaluations = 2;
    result.within_domain = strength.lower() / mean_force >= force.domain_lower();
    // Rounding of a few special functions whose arguments carry ε-relative errors:
    // ln P is accurate to about ε|ln P| absolute, which is P's relative error.
    const Real rel_error = 16 * boost::math::tools::epsilon<Real>() * (1 + (log_value < 0 ? -log_value : log_value));
    detail::finish(result, log_value, rel_error);
    return result;
}

/// P(F̄) over a grid of mean forces.
template <class Real>
struct probability_curve {
    Eigen::Array<Real, Eigen::Dynamic, 1> mean_force, value, log_value, abs_error;
    std::vector<std::size_t> evaluations;
    std::vector<bool> valid;
};

/// P at every mean force of `mean_forces` [N].
template <class Scene, class Real = typename Scene::real_type>
probability_curve<Real> crush_probability_curve(const Scene& sc, const Eigen::Array<Real, Eigen::Dynamic, 1>& mean_forces,
                                                const evaluation_options<Real>& options = {}) {
    probability_curve<Real> curve;
    const Eigen::Index n = mean_forces.size();
    curve.mean_force = mean_forces;
    curve.value.resize(n);
    curve.log_value.resize(n);
    curve.abs_error.resize(n);
    curve.evaluations.resize(static_cast<std::size_t>(n));
    curve.valid.resize(static_cast<std::size_t>(n));
    for (Eigen::Index k = 0; k < n; ++k) {
        const auto r = crush_probability(sc, Real(mean_forces[k]), options);
        curve.value[k] = r.value;
        curve.log_value[k] = r.log_value;
        curve.abs_error[k] = r.abs_error;
        curve.evaluations[static_cast<std::size_t>(k)] = r.evaluations;
        curve.valid[static_cast<std::size_t>(k)] = r.valid;
    }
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
