#ifndef CRUSHPROB_FORCE_TABULATED_HPP
#define CRUSHPROB_FORCE_TABULATED_HPP

/// \file
/// An empirical max-force pdf: a histogram with an exponential tail past the data.

#include <crushprob/core/error.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

namespace crushprob {

/// A piecewise-constant pdf over histogram bins [e_k, e_{k+1}) of the normalised
/// max force, continued past the last edge e_n by an exponential tail
/// t e^{−β(f − e_n)}, so that survivals far beyond the data stay defined.
///
/// Built from a histogram (`tabulated_force(edges, densities, tail_density, tail_rate)`)
/// or from samples (`from_samples`), where the tail is fitted by maximum likelihood
/// to the excesses over a high threshold (peaks over threshold).
template <class Real>
class tabulated_force {
public:
    /// The floating-point type of arguments and results.
    using real_type = Real;
    /// False: g(f) does not depend on the grain size.
    static constexpr bool size_conditional = false;

    /// \param edges bin edges, n + 1 ≥ 2 values, strictly increasing, the first ≥ 0
    /// \param densities pdf value of each of the n bins, ≥ 0
    /// \param tail_density pdf value just past the last edge, ≥ 0
    /// \param tail_rate decay rate β > 0 of the tail
    tabulated_force(std::vector<Real> edges, std::vector<Real> densities, Real tail_density, Real tail_rate)
        : edges_(std::move(edges)), densities_(std::move(densities)), tail_density_(tail_density), tail_rate_(tail_rate) {
        const char* model = "tabulated_force";
        if (edges_.size() < 2)
            detail::throw_invalid(model, "edges", "must hold at least two values", std::to_string(edges_.size()) + " values");
        if (densities_.size() + 1 != edges_.size())
            detail::throw_invalid(model, "densities", "must hold one value per bin (" + std::to_string(edges_.size() - 1) + ")",
                                  std::to_string(densities_.size()) + " values");
        detail::require_non_negative(model, "edges[0]", edges_[0]);
        for (std::size_t k = 1; k < edges_.size(); ++k) {
            detail::require_finite(model, ("edges[" + std::to_string(k) + "]").c_str(), edges_[k]);
            if (!(edges_[k] > edges_[k - 1]))
                detail::throw_invalid(model, ("edges[" + std::to_string(k) + "]").c_str(),
                                      "must exceed the previous edge " + detail::format_value(edges_[k - 1]),
                                      detail::format_value(edges_[k]));
        }
        for (std::size_t k = 0; k < densities_.size(); ++k)
            detail::require_non_negative(model, ("densities[" + std::to_string(k) + "]").c_str(), densities_[k]);
        detail::require_non_negative(model, "tail_density", tail_density_);
        detail::require_positive(model, "tail_rate", tail_rate_);
        survival_at_edge_.assign(edges_.size(), Real(0));
        survival_at_edge_.back() = tail_density_ / tail_rate_;
        for (std::size_t k = densities_.size(); k-- > 0;)
            survival_at_edge_[k] = survival_at_edge_[k + 1] + densities_[k] * (edges_[k + 1] - edges_[k]);
        if (!(survival_at_edge_[0] > 0)) detail::throw_invalid(model, "densities", "must not all be zero (zero mass)", "0");
    }

    /// The empirical pdf of `samples` (normalised forces ≥ 0): `bins` equal bins on
    /// [0, t], where t leaves the largest ⌈tail_fraction·N⌉ samples above it, and an
    /// exponential tail above t with rate 1/mean(excess over t) and mass equal to the
    /// fraction of samples above t. The result has mass one.
    static tabulated_force from_samples(const std::vector<Real>& samples, std::size_t bins, Real tail_fraction = Real(0.05)) {
        using std::ceil;
        const char* model = "tabulated_force::from_samples";
        if (samples.size() < 20)
            detail::throw_invalid(model, "samples", "must hold at least 20 values", std::to_string(samples.size()) + " values");
        if (bins < 1) detail::throw_invalid(model, "bins", "must be at least 1", "0");
        if (!(tail_fraction > 0 && tail_fraction <= Real(0.5)))
            detail::throw_invalid(model, "tail_fraction", "must lie in (0, 0.5]", detail::format_value(tail_fraction));
        for (std::size_t k = 0; k < samples.size(); ++k)
            detail::require_non_negative(model, ("samples[" + std::to_string(k) + "]").c_str(), samples[k]);
        std::vector<Real> sorted = samples;
        std::sort(sorted.begin(), sorted.end());
        const std::size_t n = sorted.size();
        const auto wanted_tail = static_cast<std::size_t>(ceil(tail_fraction * Real(n)));
        const Real threshold = sorted[n - 1 - std::min(wanted_tail, n - 1)];
        const auto first_above = std::upper_bound(sorted.begin(), sorted.end(), threshold);
        const auto tail_count = static_cast<std::size_t>(sorted.end() - first_above);
        if (tail_count == 0 || !(threshold > 0))
            detail::throw_invalid(model, "samples", "must have distinct values above the tail threshold",
                                  "threshold " + detail::format_value(threshold));
        Real excess = 0;
        for (auto it = first_above; it != sorted.end(); ++it) excess += *it - threshold;
        const Real rate = Real(tail_count) / excess;
        std::vector<Real> edges(bins + 1);
        for (std::size_t k = 0; k <= bins; ++k) edges[k] = threshold * Real(k) / Real(bins);
        std::vector<Real> densities(bins, Real(0));
        const Real width = threshold / Real(bins);
        for (auto it = sorted.begin(); it != first_above; ++it) {
            auto bin = static_cast<std::size_t>(*it / width);
            densities[std::min(bin, bins - 1)] += 1;
        }
        for (auto& d : densities) d /= Real(n) * width;
        return tabulated_force(std::move(edges), std::move(densities), Real(tail_count) / Real(n) * rate, rate);
    }

    /// The n + 1 bin edges e_0 < … < e_n, in normalised force f = F/F̄.
    const std::vector<Real>& edges() const { return edges_; }
    /// The pdf value of each of the n bins [e_k, e_{k+1}), per unit normalised force.
    const std::vector<Real>& densities() const { return densities_; }
    /// The tail's pdf value t at the last edge e_n, ≥ 0.
    Real tail_density() const { return tail_density_; }
    /// The tail's decay rate β > 0, per unit normalised force.
    Real tail_rate() const { return tail_rate_; }
    /// Smallest normalised force of the domain: 0 (the pdf is zero below e_0).
    Real domain_lower() const { return Real(0); }

    /// g(f) at the normalised force f: 0 below e_0, the bin's density on [e_0, e_n),
    /// t e^{−β(f − e_n)} from e_n on. Never throws.
    Real pdf(const Real& f) const {
        using std::exp;
        if (f < edges_.front()) return Real(0);
        if (f >= edges_.back()) return tail_density_ * exp(-tail_rate_ * (f - edges_.back()));
        return densities_[bin_of(f)];
    }
    /// ln g(f); −∞ below e_0 and in empty bins. Never throws.
    Real log_pdf(const Real& f) const {
        using std::log;
        if (f >= edges_.back()) return log(tail_density_) - tail_rate_ * (f - edges_.back());
        return log(pdf(f));
    }
    /// S(x) = ∫_x^∞ g, exact for the piecewise form: mass() for x ≤ e_0, linear
    /// within a bin, (t/β) e^{−β(x − e_n)} from e_n on. Never throws.
    Real survival(const Real& x) const {
        using std::exp;
        if (x >= edges_.back()) return survival_at_edge_.back() * exp(-tail_rate_ * (x - edges_.back()));
        if (x <= edges_.front()) return survival_at_edge_.front();
        const std::size_t k = bin_of(x);
        return survival_at_edge_[k + 1] + densities_[k] * (edges_[k + 1] - x);
    }
    /// ln S(x), formed in log space on the tail so that it does not underflow there.
    /// Never throws.
    Real log_survival(const Real& x) const {
        using std::log;
        if (x >= edges_.back()) return log(survival_at_edge_.back()) - tail_rate_ * (x - edges_.back());
        return log(survival(x));
    }

    /// ∫_0^∞ g = Σ_k density_k (e_{k+1} − e_k) + t/β, positive.
    Real mass() const { return survival_at_edge_.front(); }
    /// Mean normalised force ∫ f g / mass(), exact for the piecewise form (the tail
    /// contributes (t/β)(e_n + 1/β)).
    Real mean() const {
        Real moment = 0;
        for (std::size_t k = 0; k < densities_.size(); ++k)
            moment += densities_[k] * (edges_[k + 1] * edges_[k + 1] - edges_[k] * edges_[k]) / 2;
        moment += tail_density_ / tail_rate_ * (edges_.back() + 1 / tail_rate_);
        return moment / mass();
    }
    /// A copy with the densities and the tail density divided by mass(), so that its
    /// mass is one.
    /// \throws invalid_parameter if mass() overflowed to infinity (the scaled
    /// densities are then all zero)
    tabulated_force normalised() const {
        const Real scale = 1 / mass();
        std::vector<Real> densities = densities_;
        for (auto& d : densities) d *= scale;
        return tabulated_force(edges_, std::move(densities), tail_density_ * scale, tail_rate_);
    }

private:
    std::size_t bin_of(const Real& f) const {
        const auto it = std::upper_bound(edges_.begin(), edges_.end(), f);
        return static_cast<std::size_t>(it - edges_.begin()) - 1;
    }

    std::vector<Real> edges_;
    std::vector<Real> densities_;
    Real tail_density_, tail_rate_;
    std::vector<Real> survival_at_edge_;
};

}  // namespace crushprob

#endif
