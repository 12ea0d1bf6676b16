#ifndef CRUSHPROB_INTERPOLATED_CURVE_HPP
#define CRUSHPROB_INTERPOLATED_CURVE_HPP

/// \file
/// P(F̄) at many mean forces from few evaluations of the scene: ln P is a smooth
/// function of s = ln F̄ (P(F̄) = ∫ h(Φ) S(Φ/F̄) dΦ inherits the smoothness of the
/// force's survival S, and the integrals over strength and size smooth it
/// further), so over panels of s a Chebyshev series through ln P at its
/// Lobatto points stands in for one quadrature per point. The degree doubles
/// until the upper half of the series is below the tolerance's share, a panel
/// that does not converge is halved, and a panel with too few points to repay
/// its nodes takes its points one by one (docs/theory.md § 8).

#include <crushprob/core/chebyshev_series.hpp>
#include <crushprob/core/error.hpp>
#include <crushprob/core/result.hpp>
#include <crushprob/probability.hpp>

#include <Eigen/Core>

#include <boost/math/special_functions/fpclassify.hpp>
#include <boost/math/tools/precision.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numeric>
#include <vector>

namespace crushprob {
namespace detail {

/// The degree a panel starts at and the highest it doubles to: Λ_64 ≤ 3.7 keeps
/// the nodes' share (Λ times their tolerance of tol/8) under half the tolerance.
inline constexpr std::size_t interpolation_first_degree = 16;
inline constexpr std::size_t interpolation_last_degree = 64;

/// One panel's series of ln P in t ∈ [−1, 1], s = mid + half·t, and the bound of
/// its error on the panel.
template <class Real>
struct log_probability_panel {
    chebyshev_series<Real> series;
    Real mid = 0, half = 0;
    Real rel_error = 0;
    std::size_t evaluations = 0;
};

/// Fills a probability_curve over mean forces in any order, interpolating where it pays.
template <class Scene, class Real>
class curve_interpolator {
public:
    curve_interpolator(const Scene& sc, const Eigen::Array<Real, Eigen::Dynamic, 1>& mean_forces, probability_curve<Real>& curve,
                       const evaluation_options<Real>& options)
        : scene_(sc), mean_forces_(mean_forces), curve_(curve), point_options_(options), node_options_(options) {
        using std::log;
        require_tolerance(options.relative_tolerance);
        const Eigen::Index n = mean_forces.size();
        log_force_.resize(static_cast<std::size_t>(n));
        for (Eigen::Index k = 0; k < n; ++k) {
            require_curve_mean_force(mean_forces[k], k);
            log_force_[static_cast<std::size_t>(k)] = log(Real(mean_forces[k]));
        }
        order_.resize(static_cast<std::size_t>(n));
        std::iota(order_.begin(), order_.end(), Eigen::Index(0));
        if (!std::is_sorted(log_force_.begin(), log_force_.end()))
            std::stable_sort(order_.begin(), order_.end(), [&](Eigen::Index a, Eigen::Index b) {
                return log_force_[static_cast<std::size_t>(a)] < log_force_[static_cast<std::size_t>(b)];
            });
        // Below 32ε the nodes cannot be asked for their share, tol/8, which
        // require_tolerance bounds by 4ε: every point is then evaluated as such.
        const Real floor = 4 * boost::math::tools::epsilon<Real>();
        interpolate_ = options.relative_tolerance / 8 >= floor;
        if (interpolate_) node_options_.relative_tolerance = options.relative_tolerance / 8;
        node_budget_ = static_cast<std::size_t>(n) / 2;
    }

    void run() {
        size_curve(mean_forces_, curve_);
        if (mean_forces_.size() == 0) return;
        if (interpolate_)
            fill(0, order_.size());
        else
            one_by_one(0, order_.size());
    }

private:
    /// ln F̄ of the point at position `position` of the increasing order.
    const Real& s_at(std::size_t position) const { return log_force_[static_cast<std::size_t>(order_[position])]; }

    static void require_curve_mean_force(const Real& value, Eigen::Index k) {
        if (!(value > 0) || !(boost::math::isfinite)(value))
            throw_invalid("crush_probability_curve_interpolated", ("mean_forces[" + std::to_string(k) + "]").c_str(),
                          "must be positive and finite", format_value(value));
    }

    /// `carried`: evaluations of rejected panels over these points, charged to
    /// the first of them so that the curve's sum is its whole cost.
    void one_by_one(std::size_t first, std::size_t last, std::size_t carried = 0) {
        for (std::size_t p = first; p < last; ++p) {
            const Eigen::Index k = order_[p];
            store_point(crush_probability(scene_, Real(mean_forces_[k]), point_options_), k, curve_);
        }
        curve_.evaluations[static_cast<std::size_t>(order_[first])] += carried;
    }

    /// The points at positions [first, last): a panel over their span, halved
    /// where its series does not converge, one by one where it would not pay.
    void fill(std::size_t first, std::size_t last, std::size_t carried = 0) {
        const std::size_t count = last - first;
        const Real lo = s_at(first), hi = s_at(last - 1);
        // A panel costs its 17 nodes at least: below twice that, the points are
        // cheaper one by one; so is a span too narrow to map onto [−1, 1].
        const Real eps = boost::math::tools::epsilon<Real>();
        const bool too_narrow = !(hi - lo > 64 * eps * (1 + (hi < 0 ? -hi : hi)));
        const bool over_budget = rejected_nodes_ + interpolation_first_degree + 1 > node_budget_;
        if (count < 2 * (interpolation_first_degree + 1) || too_narrow || over_budget) return one_by_one(first, last, carried);
        log_probability_panel<Real> panel;
        panel.evaluations = carried;
        std::size_t nodes = 0;
        if (fit(lo, hi, count, panel, nodes)) return evaluate(first, last, panel);
        rejected_nodes_ += nodes;
        // Halve at the middle of the span; each half needs 17 nodes of its own.
        const Real middle = (lo + hi) / 2;
        std::size_t split = first;
        while (split < last && s_at(split) <= middle) ++split;
        if (split == first || split == last) return one_by_one(first, last, panel.evaluations);
        fill(first, split, panel.evaluations);
        fill(split, last);
    }

    /// ln P at the Lobatto points of [lo, hi], the degree doubled from 16 until
    /// the series converges: true with the panel, false where it does not by
    /// degree 64, where doubling would cost more nodes than half the points left
    /// or overrun the budget of rejected nodes, or where a node is invalid
    /// (outside a model's domain, or P = 0 or > 1). `nodes` counts those evaluated.
    bool fit(const Real& lo, const Real& hi, std::size_t points, log_probability_panel<Real>& panel, std::size_t& nodes) {
        using std::abs;
        using std::exp;
        panel.mid = (lo + hi) / 2;
        panel.half = (hi - lo) / 2;
        std::size_t n = interpolation_first_degree;
        std::vector<Real> values(n + 1);
        Real worst_node_error = 0, worst_rounding = 0;
        const Real eps = boost::math::tools::epsilon<Real>();
        auto node = [&](std::size_t j, std::size_t degree, Real& value) {
            const Real t = chebyshev_lobatto_point<Real>(j, degree);
            // The end nodes are the span's ends exactly.
            const Real s = j == 0 ? hi : (j == degree ? lo : Real(panel.mid + panel.half * t));
            const auto r = crush_probability(scene_, Real(exp(s)), node_options_);
            ++nodes;
            panel.evaluations += r.evaluations;
            if (!r.valid || !(boost::math::isfinite)(r.log_value)) return false;
            value = r.log_value;
            worst_node_error = (std::max)(worst_node_error, r.rel_error);
            worst_rounding = (std::max)(worst_rounding, log_value_rounding(r.log_value));
            return true;
        };
        for (std::size_t j = 0; j <= n; ++j)
            if (!node(j, n, values[j])) return false;
        for (;;) {
            panel.series = chebyshev_series<Real>::interpolant(values);
            const Real upper_half = panel.series.tail_sum(n / 2);
            // The upper half's sum is the error of the degree-n/2 series and far
            // above that of this one where the coefficients decay (theory.md § 8);
            // at the nodes' rounding it cannot fall further.
            if (upper_half <= (std::max)(Real(point_options_.relative_tolerance / 4), worst_rounding)) {
                const Real truncated = panel.series.truncate(upper_half);
                const Real node_share = chebyshev_lebesgue_bound<Real>(n) * worst_node_error;
                // Roundings: s = ln F̄ and its map to t, the nodes' exp(s), off by
                // about 4ε(|mid| + half) in s, times |dp/ds| ≤ Σ k²|c_k| / half;
                // Clenshaw's recurrence, a few ε of Σ|c_k|.
                const Real argument = panel.series.derivative_bound() / panel.half * 4 * eps * (abs(panel.mid) + panel.half);
                const Real recurrence = 4 * eps * (abs(panel.series.coefficients()[0]) + panel.series.tail_sum(0));
                panel.rel_error = upper_half + truncated + node_share + argument + recurrence;
                return true;
            }
            // Doubling adds n nodes: not where they would exceed half the points,
            // nor where, if this panel failed after all, the nodes of rejected
            // panels would pass their budget.
            if (n == interpolation_last_degree || 2 * n > points || rejected_nodes_ + nodes + n > node_budget_) return false;
            // The points of degree 2n: the old ones at even j, n new ones at odd j.
            std::vector<Real> doubled(2 * n + 1);
            for (std::size_t j = 0; j <= n; ++j) doubled[2 * j] = values[j];
            for (std::size_t j = 1; j < 2 * n; j += 2)
                if (!node(j, 2 * n, doubled[j])) return false;
            values.swap(doubled);
            n *= 2;
        }
    }

    void evaluate(std::size_t first, std::size_t last, const log_probability_panel<Real>& panel) {
        using std::exp;
        const std::size_t count = last - first;
        const Real inverse_half = 1 / panel.half;
        for (std::size_t p = first; p < last; ++p) {
            const Eigen::Index k = order_[p];
            Real t = (s_at(p) - panel.mid) * inverse_half;
            // The span's ends map to ±1 up to rounding; the series is not asked beyond.
            t = t > 1 ? Real(1) : (t < -1 ? Real(-1) : t);
            const Real log_value = panel.series(t);
            const Real value = exp(log_value);
            curve_.log_value[k] = log_value;
            curve_.value[k] = value;
            curve_.abs_error[k] = panel.rel_error * value;
            curve_.rel_error[k] = panel.rel_error;
            // The panel's evaluations dealt out so that the curve's sum is their total.
            const std::size_t before = (p - first) * panel.evaluations / count;
            curve_.evaluations[static_cast<std::size_t>(k)] = (p - first + 1) * panel.evaluations / count - before;
            curve_.valid[static_cast<std::size_t>(k)] = !(value > 1);
        }
    }

    const Scene& scene_;
    const Eigen::Array<Real, Eigen::Dynamic, 1>& mean_forces_;
    probability_curve<Real>& curve_;
    evaluation_options<Real> point_options_, node_options_;
    bool interpolate_ = false;
    // Nodes of panels rejected so far, and their budget, half the points: so a
    // curve whose series never converge costs at most about 1.5 times its points.
    std::size_t rejected_nodes_ = 0, node_budget_ = 0;
    std::vector<Real> log_force_;
    std::vector<Eigen::Index> order_;
};

}  // namespace detail

/// P at every mean force of `mean_forces` [N] (any order), into `curve`, as
/// crush_probability_curve gives it but from far fewer evaluations of the scene
/// when the points are many: over panels of ln F̄, a Chebyshev series through
/// ln P at 17 to 65 Lobatto points (evaluated at a tolerance of tol/8) gives the
/// points between them. Each point's abs_error bounds the series' error on its
/// panel (its upper half, the coefficients dropped, the nodes' errors times the
/// Lebesgue constant and the roundings; docs/theory.md § 8), so it may exceed
/// what crush_probability reports for the same point. `evaluations` deals each
/// panel's evaluations out over its points (0, 1 or more each), so that their
/// sum over the curve is what it cost. Points a panel would not repay
/// (fewer than 34 in it, or a span where the series does not converge within
/// 65 nodes and cannot be halved usefully, or where a node is invalid) are
/// evaluated one by one, exactly as crush_probability_curve does; so are all
/// points when the tolerance is below 32ε, and the remaining points once the
/// nodes of rejected panels reach half the points (a curve whose series never
/// converge costs at most about 1.5 times its points one by one). An exception
/// from an evaluation at a node propagates, as one at a point would.
/// \throws invalid_parameter naming `mean_forces[k]` for a point that is not
/// positive and finite, or for a tolerance outside [4ε, 1), before any evaluation
template <class Scene, class Real = typename Scene::real_type>
void crush_probability_curve_interpolated(const Scene& sc, const Eigen::Array<Real, Eigen::Dynamic, 1>& mean_forces,
                                          probability_curve<Real>& curve, const evaluation_options<Real>& options = {}) {
    detail::curve_interpolator<Scene, Real>(sc, mean_forces, curve, options).run();
}

/// P at every mean force of `mean_forces` [N], interpolated where it pays (above).
template <class Scene, class Real = typename Scene::real_type>
probability_curve<Real> crush_probability_curve_interpolated(const Scene& sc, const Eigen::Array<Real, Eigen::Dynamic, 1>& mean_forces,
                                                             const evaluation_options<Real>& options = {}) {
    probability_curve<Real> curve;
    crush_probability_curve_interpolated(sc, mean_forces, curve, options);
    return curve;
}

}  // namespace crushprob

#endif
