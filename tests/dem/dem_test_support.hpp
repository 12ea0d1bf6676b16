#ifndef CRUSHPROB_DEM_TEST_SUPPORT_HPP
#define CRUSHPROB_DEM_TEST_SUPPORT_HPP

#include "dem/preparation.hpp"
#include "dem/simulation.hpp"

#include <cmath>
#include <limits>
#include <memory>
#include <vector>

namespace dem_test {

namespace dem = crushprob::dem;

/// A box with all six walls at +-half_side around the origin, not moving.
inline dem::box_walls cube(double half_side) {
    dem::box_walls w;
    w.position = {-half_side, half_side, -half_side, half_side, -half_side, half_side};
    return w;
}

/// The paper's law with every dissipation switched off.
inline dem::contact_law undamped_law() {
    dem::contact_law law;
    law.local_damping = 0.0;
    return law;
}

/// Preparation of a small box: the paper's radii and porosity, fewer steps.
inline dem::preparation_settings small_preparation(std::size_t particles, double width, std::int64_t growth_steps,
                                                   std::int64_t settle_steps) {
    dem::preparation_settings prep;
    prep.particles = particles;
    prep.width = width;
    prep.growth_steps = growth_steps;
    prep.settle_steps_max = settle_steps;
    return prep;
}

/// A small jammed sample: radius expansion with friction 0.5 leaves it under
/// a mean stress of order 1 MPa (see docs/dem.md); preparation is told to
/// keep it rather than grow it again with less friction.
inline std::unique_ptr<dem::simulation> small_jammed_sample(std::size_t particles, double width,
                                                            std::uint64_t seed = 7, int threads = 1) {
    dem::preparation_settings prep = small_preparation(particles, width, 10000, 10000);
    prep.seed = seed;
    prep.threads = threads;
    prep.max_prepared_stress = std::numeric_limits<double>::infinity();  // keep it jammed
    return dem::prepare_sample(prep, nullptr);
}

}  // namespace dem_test

#endif
