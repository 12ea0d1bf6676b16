#ifndef CRUSHPROB_FIT_HISTOGRAM_HPP
#define CRUSHPROB_FIT_HISTOGRAM_HPP

/// \file
/// Histograms of the normalised maximum force f = F/F̄ with counting errors:
/// linear bins in the body, log-spaced bins in the tail, and optionally cells
/// in (f, I_R) for the size-conditional fit of Eq. 11.

#include <crushprob/core/error.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

namespace crushprob {

/// How the force samples are binned.
struct histogram_options {
    /// Number of equal-width bins over [0, tail_start).
    std::size_t body_bins = 20;
    /// Normalised force f where bins switch from linear to log-spaced (dimensionless, > 0).
    double tail_start = 2.0;
    /// Number of log-spaced bins over [tail_start, f_max] before merging.
    std::size_t tail_bins = 12;
    /// Tail bins are merged from the top down until each holds at least this many
    /// samples, so the semi-log tail has no empty bins and Pearson χ² stays meaningful.
    std::size_t min_tail_count = 5;
    /// F̄ [N] that normalises the forces; 0 means the sample mean.
    double normalising_force = 0;
    /// Number of equal-width radius-index cells over [0, 1] (2-D histogram only).
    std::size_t radius_bins = 5;
    /// R_min [m] of Eq. 10's radius index; radius_min = radius_max = 0 means the sample's extremes.
    double radius_min = 0;
    /// R_max [m] of Eq. 10's radius index.
    double radius_max = 0;
};

/// One bin of the histogram of f.
struct histogram_bin {
    double lower = 0;           ///< lower edge in f
    double upper = 0;           ///< upper edge in f
    double centre = 0;          ///< arithmetic midpoint in the body, geometric midpoint in the tail
    double width = 0;           ///< upper − lower
    std::size_t count = 0;      ///< samples in [lower, upper) (the last bin is closed)
    double density = 0;         ///< count / (N width): the pdf estimate, 1/(unit f)
    double standard_error = 0;  ///< √count / (N width), the Poisson counting error (0 for an empty bin)
};

/// The pdf of f = F/F̄ as a histogram.
struct force_histogram {
    /// F̄ [N] used to normalise.
    double mean_force = 0;
    /// The normalised samples f_i = F_i/F̄ in input order (kept for moment estimates and unbinned fits).
    std::vector<double> samples;
    /// Bin edges in f, increasing; bins.size() + 1 of them.
    std::vector<double> edges;
    /// The bins, in increasing f.
    std::vector<histogram_bin> bins;
    /// Index of the first log-spaced bin (== bins.size() when there is no tail).
    std::size_t first_tail_bin = 0;
    /// Number of samples N.
    std::size_t sample_count() const { return samples.size(); }
};

/// One (f, I_R) cell of the 2-D histogram. Its density is the joint density of
/// (f, I_R), count / (N Δf ΔI); with radii uniform in [R_min, R_max], as in the
/// paper, that equals the conditional pdf g(f | I_R).
struct histogram_cell {
    histogram_bin force_bin;    ///< f-range, count, density and error (density and error are joint)
    double index_lower = 0;     ///< lower radius index of the cell
    double index_upper = 0;     ///< upper radius index of the cell
};

/// The joint pdf of (f, I_R) on a grid of cells: rows are radius-index bins, columns f bins.
struct force_radius_histogram {
    double mean_force = 0;      ///< F̄ [N]
    double radius_min = 0;      ///< R_min [m] of the radius index
    double radius_max = 0;      ///< R_max [m]
    std::vector<double> samples;         ///< f_i
    std::vector<double> radius_indices;  ///< I_R,i
    std::vector<double> force_edges;     ///< shared f edges of every row
    std::vector<double> index_edges;     ///< radius-index edges, 0 … 1
    std::vector<histogram_cell> cells;   ///< row-major: cells[row * columns() + column]
    /// Number of radius-index rows.
    std::size_t rows() const { return index_edges.empty() ? 0 : index_edges.size() - 1; }
    /// Number of f columns.
    std::size_t columns() const { return force_edges.empty() ? 0 : force_edges.size() - 1; }
    /// The cell in radius row `row` and f column `column` (unchecked).
    const histogram_cell& cell(std::size_t row, std::size_t column) const { return cells[row * columns() + column]; }
    /// Number of samples N.
    std::size_t sample_count() const { return samples.size(); }
};

namespace detail {

inline void require_count(const char* model, const char* parameter, std::size_t value, std::size_t at_least) {
    if (value < at_least)
        throw_invalid(model, parameter, "must be at least " + std::to_string(at_least), std::to_string(value));
}

/// Checks the forces and returns f = F/F̄.
inline std::vector<double> normalise_forces(const char* model, const std::vector<double>& forces,
                                            double normalising_force, double& mean_force) {
    if (forces.size() < 2) throw_invalid(model, "max_forces", "must hold at least 2 samples", std::to_string(forces.size()));
    double sum = 0;
    for (std::size_t i = 0; i < forces.size(); ++i) {
        const double value = forces[i];
        if (!std::isfinite(value) || value < 0)
            throw_invalid(model, "max_forces", "must be finite and non-negative (sample " + std::to_string(i) + ")",
                          format_value(value));
        sum += value;
    }
    require_non_negative(model, "normalising_force", normalising_force);
    mean_force = normalising_force > 0 ? normalising_force : sum / static_cast<double>(forces.size());
    if (!(mean_force > 0)) throw_invalid(model, "max_forces", "must not all be zero", "mean 0");
    std::vector<double> f(forces.size());
    for (std::size_t i = 0; i < forces.size(); ++i) f[i] = forces[i] / mean_force;
    return f;
}

inline void check_histogram_options(const char* model, const histogram_options& options) {
    require_count(model, "body_bins", options.body_bins, 1);
    require_positive(model, "tail_start", options.tail_start);
}

/// Index of the bin holding x, with the top edge closed; edges.size() − 1 marks outside.
inline std::size_t bin_index(const std::vector<double>& edges, double x) {
    const std::size_t bins = edges.size() - 1;
    if (x < edges.front() || x > edges.back()) return bins;
    if (x == edges.back()) return bins - 1;
    return static_cast<std::size_t>(std::upper_bound(edges.begin(), edges.end(), x) - edges.begin()) - 1;
}

inline std::vector<std::size_t> count_in(const std::vector<double>& edges, const std::vector<double>& f) {
    std::vector<std::size_t> counts(edges.size() - 1, 0);
    for (double x : f) {
        const std::size_t k = bin_index(edges, x);
        if (k < counts.size()) ++counts[k];
    }
    return counts;
}

/// Linear edges over [0, tail_start), then log-spaced edges to f_max merged
/// from the top until every tail bin has min_tail_count samples.
inline std::vector<double> force_edges(const std::vector<double>& f, const histogram_options& options,
                                       std::size_t& first_tail_bin) {
    const double f_max = *std::max_element(f.begin(), f.end());
    std::vector<double> edges;
    for (std::size_t k = 0; k <= options.body_bins; ++k)
        edges.push_back(options.tail_start * static_cast<double>(k) / static_cast<double>(options.body_bins));
    first_tail_bin = options.body_bins;
    if (options.tail_bins == 0 || !(f_max > options.tail_start)) {
        if (f_max > options.tail_start) edges.back() = f_max;  // no tail bins: stretch the last body bin
        return edges;
    }
    std::vector<double> tail;
    for (std::size_t k = 0; k <= options.tail_bins; ++k)
        tail.push_back(options.tail_start *
                       std::pow(f_max / options.tail_start, static_cast<double>(k) / static_cast<double>(options.tail_bins)));
    tail.back() = f_max;
    const std::vector<std::size_t> counts = count_in(tail, f);
    std::vector<double> kept{tail.back()};  // from the top down
    std::size_t accumulated = 0;
    for (std::size_t k = counts.size(); k-- > 0;) {
        accumulated += counts[k];
        if (accumulated >= options.min_tail_count && k > 0) {
            kept.push_back(tail[k]);
            accumulated = 0;
        }
    }
    // Leftover bottom bins short of min_tail_count join the group above them.
    if (accumulated > 0 && accumulated < options.min_tail_count && kept.size() > 1) kept.pop_back();
    kept.push_back(options.tail_start);
    for (std::size_t k = kept.size() - 1; k-- > 0;) edges.push_back(kept[k]);
    return edges;
}

inline histogram_bin make_bin(double lower, double upper, bool log_spaced, std::size_t count, double normaliser) {
    histogram_bin bin;
    bin.lower = lower;
    bin.upper = upper;
    bin.width = upper - lower;
    bin.centre = log_spaced ? std::sqrt(lower * upper) : (lower + upper) / 2;
    bin.count = count;
    bin.density = static_cast<double>(count) / (normaliser * bin.width);
    bin.standard_error = std::sqrt(static_cast<double>(count)) / (normaliser * bin.width);
    return bin;
}

}  // namespace detail

/// Histogram of the normalised per-particle maximum normal force.
/// \param max_forces per-particle maximum normal contact forces F_i [N], finite and ≥ 0, at least 2
/// \param options binning and normalisation
/// \throws invalid_parameter naming the offending sample or option
inline force_histogram make_force_histogram(const std::vector<double>& max_forces, const histogram_options& options = {}) {
    const char* model = "make_force_histogram";
    detail::check_histogram_options(model, options);
    force_histogram histogram;
    histogram.samples = detail::normalise_forces(model, max_forces, options.normalising_force, histogram.mean_force);
    histogram.edges = detail::force_edges(histogram.samples, options, histogram.first_tail_bin);
    const std::vector<std::size_t> counts = detail::count_in(histogram.edges, histogram.samples);
    const double n = static_cast<double>(histogram.samples.size());
    for (std::size_t k = 0; k < counts.size(); ++k)
        histogram.bins.push_back(detail::make_bin(histogram.edges[k], histogram.edges[k + 1],
                                                  k >= histogram.first_tail_bin, counts[k], n));
    return histogram;
}

/// Joint histogram of (f, I_R) with I_R = (R − R_min)/(R_max − R_min) (Eq. 10).
/// The f edges are those make_force_histogram would choose for all samples.
/// \param max_forces F_i [N], finite and ≥ 0
/// \param radii R_i [m], finite and > 0, one per force, inside [radius_min, radius_max] when those are given
/// \param options binning and normalisation as for make_force_histogram
/// (body_bins ≥ 1, tail_start > 0), plus radius_bins ≥ 1 cells of I_R and
/// R_min < R_max [m] (both 0: the sample's extremes)
/// \throws invalid_parameter naming the offending sample or option
inline force_radius_histogram make_force_radius_histogram(const std::vector<double>& max_forces,
                                                          const std::vector<double>& radii,
                                                          const histogram_options& options = {}) {
    const char* model = "make_force_radius_histogram";
    detail::check_histogram_options(model, options);
    detail::require_count(model, "radius_bins", options.radius_bins, 1);
    if (radii.size() != max_forces.size())
        detail::throw_invalid(model, "radii", "must hold one radius per force (" + std::to_string(max_forces.size()) + ")",
                              std::to_string(radii.size()));
    force_radius_histogram histogram;
    histogram.samples = detail::normalise_forces(model, max_forces, options.normalising_force, histogram.mean_force);
    for (std::size_t i = 0; i < radii.size(); ++i)
        if (!std::isfinite(radii[i]) || !(radii[i] > 0))
            detail::throw_invalid(model, "radii", "must be finite and positive (sample " + std::to_string(i) + ")",
                                  detail::format_value(radii[i]));
    if (options.radius_min == 0 && options.radius_max == 0) {
        histogram.radius_min = *std::min_element(radii.begin(), radii.end());
        histogram.radius_max = *std::max_element(radii.begin(), radii.end());
    } else {
        histogram.radius_min = options.radius_min;
        histogram.radius_max = options.radius_max;
    }
    detail::require_ordered(model, "radius_min", histogram.radius_min, "radius_max", histogram.radius_max);
    const double span = histogram.radius_max - histogram.radius_min;
    for (std::size_t i = 0; i < radii.size(); ++i) {
        if (radii[i] < histogram.radius_min || radii[i] > histogram.radius_max)
            detail::throw_invalid(model, "radii", "must lie in [radius_min, radius_max] (sample " + std::to_string(i) + ")",
                                  detail::format_value(radii[i]));
        histogram.radius_indices.push_back((radii[i] - histogram.radius_min) / span);
    }
    std::size_t first_tail_bin = 0;
    histogram.force_edges = detail::force_edges(histogram.samples, options, first_tail_bin);
    for (std::size_t k = 0; k <= options.radius_bins; ++k)
        histogram.index_edges.push_back(static_cast<double>(k) / static_cast<double>(options.radius_bins));
    const std::size_t rows = histogram.rows(), columns = histogram.columns();
    std::vector<std::size_t> counts(rows * columns, 0);
    for (std::size_t i = 0; i < histogram.samples.size(); ++i) {
        const std::size_t column = detail::bin_index(histogram.force_edges, histogram.samples[i]);
        const std::size_t row = detail::bin_index(histogram.index_edges, histogram.radius_indices[i]);
        if (column < columns && row < rows) ++counts[row * columns + column];
    }
    const double n = static_cast<double>(histogram.samples.size());
    for (std::size_t row = 0; row < rows; ++row) {
        const double index_width = histogram.index_edges[row + 1] - histogram.index_edges[row];
        for (std::size_t column = 0; column < columns; ++column) {
            histogram_cell cell;
            cell.force_bin = detail::make_bin(histogram.force_edges[column], histogram.force_edges[column + 1],
                                              column >= first_tail_bin, counts[row * columns + column], n * index_width);
            cell.index_lower = histogram.index_edges[row];
            cell.index_upper = histogram.index_edges[row + 1];
            histogram.cells.push_back(cell);
        }
    }
    return histogram;
}

}  // namespace crushprob

#endif
