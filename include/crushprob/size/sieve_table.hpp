#ifndef CRUSHPROB_SIZE_SIEVE_TABLE_HPP
#define CRUSHPROB_SIZE_SIEVE_TABLE_HPP

/// \file
/// A grading table (diameter vs cumulative percent passing) as a size model.

#include <crushprob/core/error.hpp>
#include <crushprob/size/detail/radius_span.hpp>

#include <boost/math/special_functions/fpclassify.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace crushprob {

/// What the percentages of a grading table count.
enum class size_basis {
    /// percent of the number of grains finer than the diameter;
    number,
    /// percent of the mass (sieve analysis); converted to numbers, assuming
    /// grains of one density and shape, so that grain mass ∝ D³.
    mass
};

/// Size model from a grading table: rows (D_j, P_j), j = 0..n-1, with the
/// cumulative fraction passing linear in D between rows for the given basis.
///
/// Number basis: the number cdf is piecewise linear in D, hence in I
/// (I = (D - D_0)/(D_{n-1} - D_0)), and k(I) is piecewise constant.
/// Mass basis: the mass density is constant, c_j = ΔP_j/(100 ΔD_j), on each
/// segment, so the number density is n(D) = (c_j/W)/D³ with
/// W = Σ_j ΔP_j/100 (D_j + D_{j+1})/(2 D_j² D_{j+1}²), and the number cdf is
/// N_j + (c_j/W)(D - D_j)(D + D_j)/(2 D_j² D²) on segment j (docs/theory.md).
/// Rmin = D_0/2, Rmax = D_{n-1}/2.
template <class Real>
class sieve_table_size : public detail::radius_span<Real> {
public:
    /// The floating-point type of arguments and results.
    using real_type = Real;

    /// \param diameters_m     D_j [m], at least two rows, positive, finite, strictly increasing
    /// \param percent_passing P_j [%], finite, non-decreasing, P_0 = 0, P_{n-1} = 100
    /// \param basis           whether P counts grains (number) or their mass (mass)
    /// \throws invalid_parameter naming the offending row, e.g. 'diameters_m[3]'
    sieve_table_size(std::vector<Real> diameters_m, std::vector<Real> percent_passing,
                     size_basis basis)
        : detail::radius_span<Real>(model, validated_radii(diameters_m, percent_passing)),
          basis_(basis), diameters_(std::move(diameters_m)) {
        const std::size_t n = diameters_.size();
        const Real d0 = diameters_.front();
        const Real width = diameters_.back() - d0;
        nodes_.resize(n);
        for (std::size_t j = 0; j < n; ++j) nodes_[j] = (diameters_[j] - d0) / width;
        nodes_.back() = Real(1);
        cumulative_.assign(n, Real(0));
        coefficient_.assign(n - 1, Real(0));
        if (basis_ == size_basis::number) {
            for (std::size_t j = 0; j < n; ++j) cumulative_[j] = percent_passing[j] / 100;
            for (std::size_t j = 0; j + 1 < n; ++j)
                coefficient_[j] = (cumulative_[j + 1] - cumulative_[j]) / (nodes_[j + 1] - nodes_[j]);
            return;
        }
        // Mass basis: segment weights w_j = ∫ c_j/D³ dD, in a form without ΔD.
        std::vector<Real> weight(n - 1);
        Real total = 0;
        for (std::size_t j = 0; j + 1 < n; ++j) {
            const Real& lo = diameters_[j];
            const Real& hi = diameters_[j + 1];
            weight[j] = (percent_passing[j + 1] - percent_passing[j]) / 100 * (lo + hi) /
                        (2 * lo * lo * hi * hi);
            total += weight[j];
        }
        for (std::size_t j = 0; j + 1 < n; ++j) {
            cumulative_[j + 1] = cumulative_[j] + weight[j] / total;
            coefficient_[j] = (percent_passing[j + 1] - percent_passing[j]) / 100 /
                              (diameters_[j + 1] - diameters_[j]) / total;
        }
        cumulative_.back() = Real(1);
    }

    // radius_min() = D_0/2, radius_max() = D_{n-1}/2, radius(I), index(R):
    // from detail::radius_span.

    /// The basis the table was given in.
    size_basis basis() const { return basis_; }

    /// k(I), the number density in I; right-continuous at the table rows, 0 outside [0, 1].
    Real pdf(const Real& index) const {
        detail::require_index_argument(model, index);
        if (index < 0 || index > 1) return Real(0);
        const std::size_t j = segment(index);
        if (basis_ == size_basis::number) return coefficient_[j];
        const Real d = diameter_in(j, index);
        // n(D) dD/dI with dD/dI = D_{n-1} - D_0.
        return coefficient_[j] / (d * d * d) * (diameters_.back() - diameters_.front());
    }
    /// The number fraction of grains with index <= I; 0 below 0, 1 above 1.
    Real cdf(const Real& index) const {
        detail::require_index_argument(model, index);
        if (!(index > 0)) return Real(0);
        if (!(index < 1)) return Real(1);
        const std::size_t j = segment(index);
        if (basis_ == size_basis::number)
            return cumulative_[j] + coefficient_[j] * (index - nodes_[j]);
        const Real& dj = diameters_[j];
        const Real gap = offset_in(j, index);
        const Real d = dj + gap;
        // The D-dependent factor first: gap·(D + D_j)·c can underflow on its own.
        return cumulative_[j] + coefficient_[j] * (gap * ((d + dj) / (2 * dj * dj * d * d)));
    }
    /// The smallest I with cdf(I) >= p, in closed form per segment. \param p in [0, 1]
    Real quantile(const Real& p) const {
        using std::sqrt;
        detail::require_size_probability(model, p);
        if (p == 0) return Real(0);
        // First row whose cumulative fraction reaches p: segments of zero
        // mass (flat rows) are skipped, as the definition of the quantile asks.
        const auto it = std::lower_bound(cumulative_.begin() + 1, cumulative_.end(), p);
        const std::size_t k = it == cumulative_.end() ? cumulative_.size() - 1
                                                      : static_cast<std::size_t>(it - cumulative_.begin());
        if (cumulative_[k] == p) return nodes_[k];
        const std::size_t j = k - 1;
        const Real q = p - cumulative_[j];
        if (basis_ == size_basis::number) return nodes_[j] + q / coefficient_[j];
        // Solve c (D² - D_j²)/(2 D_j² D²) = q: D = D_j/√(1 - t), t = 2 q D_j²/c,
        // and D - D_j = D_j t/(√(1-t)(1 + √(1-t))) without cancellation for small t.
        const Real& dj = diameters_[j];
        const Real t = 2 * q * dj * dj / coefficient_[j];
        const Real root = sqrt(1 - t);
        const Real gap = dj * t / (root * (1 + root));
        return nodes_[j] + gap / (diameters_.back() - diameters_.front());
    }
    /// The interior table rows as indices: the pdf jumps (number basis) or
    /// changes its law (mass basis) there.
    std::vector<Real> break_points() const {
        return std::vector<Real>(nodes_.begin() + 1, nodes_.end() - 1);
    }

private:
    static constexpr const char* model = "sieve_table_size";

    static std::string row(const char* name, std::size_t j) {
        return std::string(name) + "[" + std::to_string(j) + "]";
    }

    /// Checks the table; returns (Rmin, Rmax) = half its first and last diameters.
    static std::pair<Real, Real> validated_radii(const std::vector<Real>& d,
                                                 const std::vector<Real>& percent) {
        if (d.size() < 2)
            detail::throw_invalid(model, "diameters_m", "must have at least two rows",
                                  std::to_string(d.size()) + " rows");
        if (percent.size() != d.size())
            detail::throw_invalid(model, "percent_passing",
                                  "must have as many rows as 'diameters_m' (" +
                                      std::to_string(d.size()) + ")",
                                  std::to_string(percent.size()) + " rows");
        for (std::size_t j = 0; j < d.size(); ++j) {
            const std::string dname = row("diameters_m", j);
            const std::string pname = row("percent_passing", j);
            detail::require_positive(model, dname.c_str(), d[j]);
            detail::require_finite(model, pname.c_str(), percent[j]);
            if (j == 0) continue;
            if (!(d[j] > d[j - 1]))
                detail::throw_invalid(model, dname.c_str(),
                                      "must exceed " + row("diameters_m", j - 1) + " = " +
                                          detail::format_value(d[j - 1]),
                                      detail::format_value(d[j]));
            if (percent[j] < percent[j - 1])
                detail::throw_invalid(model, pname.c_str(),
                                      "must not be below " + row("percent_passing", j - 1) +
                                          " = " + detail::format_value(percent[j - 1]),
                                      detail::format_value(percent[j]));
        }
        if (percent.front() != 0)
            detail::throw_invalid(model, "percent_passing[0]", "must be 0",
                                  detail::format_value(percent.front()));
        if (percent.back() != 100)
            detail::throw_invalid(model, row("percent_passing", percent.size() - 1).c_str(),
                                  "must be 100", detail::format_value(percent.back()));
        return {d.front() / 2, d.back() / 2};
    }

    /// The segment j with nodes_[j] <= I < nodes_[j+1] (the last one for I = 1).
    std::size_t segment(const Real& index) const {
        const auto it = std::upper_bound(nodes_.begin(), nodes_.end(), index);
        const std::size_t above = static_cast<std::size_t>(it - nodes_.begin());
        return std::min(above == 0 ? 0 : above - 1, nodes_.size() - 2);
    }
    /// D - D_j for the diameter at index I, from I - I_j: exact as I → I_j.
    Real offset_in(std::size_t j, const Real& index) const {
        return (index - nodes_[j]) * (diameters_.back() - diameters_.front());
    }
    Real diameter_in(std::size_t j, const Real& index) const {
        return diameters_[j] + offset_in(j, index);
    }

    size_basis basis_;
    std::vector<Real> diameters_;
    std::vector<Real> nodes_;
    std::vector<Real> cumulative_;
    std::vector<Real> coefficient_;
};

}  // namespace crushprob

#endif
