#ifndef CRUSHPROB_SIZE_DETAIL_RADIUS_SPAN_HPP
#define CRUSHPROB_SIZE_DETAIL_RADIUS_SPAN_HPP

/// \file
/// The affine map between radius R and radius index I = (R - Rmin)/(Rmax - Rmin)
/// (Eq. 10) and the argument checks every size model shares.

#include <crushprob/core/error.hpp>

namespace crushprob {
namespace detail {

/// [Rmin, Rmax] and the map R <-> I; the owning model validates the bounds.
template <class Real>
class radius_span {
public:
    radius_span(Real r_min, Real r_max) : r_min_(r_min), r_max_(r_max), width_(r_max - r_min) {}

    const Real& r_min() const { return r_min_; }
    const Real& r_max() const { return r_max_; }
    /// Rmax - Rmin [m]: dR/dI, the Jacobian between densities in R and in I.
    const Real& width() const { return width_; }

    /// R(I), measured from the nearer end so that R(0) = Rmin and R(1) = Rmax
    /// exactly and radii near either end keep their relative accuracy.
    Real radius(const char* model, const Real& index) const {
        require_in_closed_range(model, "I", index, Real(0), Real(1));
        if (index <= Real(0.5)) return r_min_ + index * width_;
        return r_max_ - (1 - index) * width_;
    }

    /// I(R) for R in [Rmin, Rmax]; index(Rmax) = 1 exactly.
    Real index(const char* model, const Real& radius) const {
        require_in_closed_range(model, "R", radius, r_min_, r_max_);
        return (radius - r_min_) / width_;
    }

private:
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
