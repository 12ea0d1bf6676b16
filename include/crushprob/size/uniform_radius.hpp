#ifndef CRUSHPROB_SIZE_UNIFORM_RADIUS_HPP
#define CRUSHPROB_SIZE_UNIFORM_RADIUS_HPP

/// \file
/// Radii uniform on [Rmin, Rmax] (the paper's DEM sample: 1 to 2 mm), so the
/// radius index is uniform on [0, 1].

#include <crushprob/core/error.hpp>
#include <crushprob/size/detail/radius_span.hpp>

#include <vector>

namespace crushprob {

/// k(I) = 1 on [0, 1]: R uniform on [r_min, r_max] [m].
template <class Real>
class uniform_radius : public detail::radius_span<Real> {
public:
    /// The floating-point type of arguments and results.
    using real_type = Real;

    /// \param r_min Rmin > 0 [m], finite
    /// \param r_max Rmax > Rmin [m], finite
    uniform_radius(Real r_min, Real r_max) : detail::radius_span<Real>(model, r_min, r_max) {
        detail::require_positive(model, "r_min", r_min);
        detail::require_ordered(model, "r_min", r_min, "r_max", r_max);
    }

    // radius_min(), radius_max(), radius(I), index(R): from detail::radius_span.

    /// k(I): 1 on [0, 1], 0 outside. \param index any I but NaN
    Real pdf(const Real& index) const {
        detail::require_index_argument(model, index);
        return index >= 0 && index <= 1 ? Real(1) : Real(0);
    }
    /// I on [0, 1]; 0 below, 1 above. \param index any I but NaN
    Real cdf(const Real& index) const {
        detail::require_index_argument(model, index);
        if (!(index > 0)) return Real(0);
        if (!(index < 1)) return Real(1);
        return index;
    }
    /// I with cdf(I) = p, i.e. p itself. \param p in [0, 1]
    Real quantile(const Real& p) const {
        detail::require_size_probability(model, p);
        return p;
    }
    /// No interior kinks: an empty list.
    std::vector<Real> break_points() const { return {}; }

private:
    static constexpr const char* model = "uniform_radius";
};

}  // namespace crushprob

#endif
