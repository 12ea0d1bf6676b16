#ifndef CRUSHPROB_SIZE_DETAIL_RADIUS_SPAN_HPP
#define CRUSHPROB_SIZE_DETAIL_RADIUS_SPAN_HPP

/// \file
/// The affine map between radius R and radius index I = (R - Rmin)/(Rmax - Rmin)
/// (Eq. 10), shared by every size model as a base, and the argument checks.

#include <crushprob/core/error.hpp>

#include <utility>

namespace crushprob {
namespace detail {

/// The members of the size concept that only depend on [Rmin, Rmax]; a size
/// model derives from it and validates the bounds itself (it knows their names).
template <class Real>
class radius_span {
public:
    /// Rmin [m].
    Real radius_min() const { return r_min_; }
    /// Rmax [m].
    Real radius_max() const { return r_max_; }

    /// R(I) [m], measured from the nearer end so that R(0) = Rmin and
    /// R(1) = Rmax exactly and radii near either end keep their relative accuracy.
    /// \param index I in [0, 1]
    Real radius(const Real& index) const {
        require_in_closed_range(model_, "I", index, Real(0), Real(1));
        if (index <= Real(0.5)) return r_min_ + index * width_;
        return r_max_ - (1 - index) * width_;
    }

    /// I(R) = (R - Rmin)/(Rmax - Rmin); index(Rmax) = 1 exactly.
    /// \param radius R in [Rmin, Rmax] [m]
    Real index(const Real& radius) const {
        require_in_closed_range(model_, "R", radius, r_min_, r_max_);
        return (radius - r_min_) / width_;
    }

protected:
    radius_span(const char* model, Real r_min, Real r_max)
        : model_(model), r_min_(r_min), r_max_(r_max), width_(r_max - r_min) {}
    /// From (Rmin, Rmax), for a model that computes both in one checked step.
    radius_span(const char* model, const std::pair<Real, Real>& bounds)
        : radius_span(model, bounds.first, bounds.second) {}

    /// Rmax - Rmin [m]: dR/dI, the Jacobian between densities in R and in I.
    const Real& radius_width() const { return width_; }

private:
    const char* model_;
    Real r_min_;
    Real r_max_;
    Real width_;
};

/// pdf(I) and cdf(I) accept any I but NaN (0 and 1 beyond the support).
template <class Real>
void require_index_argument(const char* model, const Real& index) {
    require_not_nan(model, "I", index);
}

template <class Real>
void require_size_probability(const char* model, const Real& p) {
    require_in_closed_range(model, "p", p, Real(0), Real(1));
}

}  // namespace detail
}  // namespace crushprob

#endif
