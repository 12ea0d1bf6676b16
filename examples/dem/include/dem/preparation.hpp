#ifndef CRUSHPROB_DEM_PREPARATION_HPP
#define CRUSHPROB_DEM_PREPARATION_HPP

/// \file
/// Sample preparation by radius expansion, deterministic for a given seed.
///
/// The paper pluviated 8943 spheres into a 60 x 60 x 72 mm box and reached a
/// porosity of 44.8 %. Here the cross-section is kept (60 x 60 mm) and the
/// height is chosen so that the drawn spheres fill the box at the target
/// porosity exactly (about 70.7 mm for 8943 spheres with radii uniform in
/// [1, 2] mm): spheres are placed at random without overlap at a fraction of
/// their radius, then grown to full size inside fixed frictionless walls, then
/// left to settle. Porosity is therefore a construction input, not a result;
/// the stress it leaves is reported (near zero unless the target is denser
/// than the packing can take without load).

#include "dem/simulation.hpp"

#include <cstdint>
#include <iosfwd>
#include <memory>

namespace crushprob::dem {

struct preparation_settings {
    std::size_t particles = 8943;
    std::uint64_t seed = 1;
    double radius_min = 1e-3, radius_max = 2e-3;  ///< m, radii uniform in [min, max]
    double width = 0.06;                          ///< m, x and y side of the box
    double target_porosity = 0.448;
    double initial_radius_fraction = 0.6;  ///< radii at placement, as a fraction of the final ones
    double friction_during_growth = 0.5;   ///< ball friction while growing (walls stay frictionless)
    /// Near-zero stress, as the issue asks: a packing left above this axial
    /// wall stress [Pa] jammed before its spheres reached full size, and is
    /// grown again from the same placement with friction_during_growth
    /// lowered by friction_step, down to 0. Infinity keeps the first packing
    /// (the tests' ready-loaded samples).
    double max_prepared_stress = 1e3;
    double friction_step = 0.1;
    std::int64_t growth_steps = 20000;
    std::int64_t settle_steps_max = 40000;
    double settle_unbalanced_ratio = 1e-2;  ///< stop settling below this unbalanced-force ratio
    double timestep_factor = reference_timestep_factor;  ///< dt = factor sqrt(m_min / k_n)
    double skin = 1e-4;
    int threads = 1;
    vector_isa vector_loops = vector_isa::avx512;  ///< run_settings::vector_loops
    contact_law law;  ///< the law of the simulation once prepared
};

/// Draws radii and positions, grows and settles (again with less friction
/// while the result is above max_prepared_stress). Progress (if `progress`
/// is not null) is a line every few seconds and one per packing grown.
std::unique_ptr<simulation> prepare_sample(const preparation_settings& settings, std::ostream* progress);

/// Solid volume fraction complement: 1 - sum of sphere volumes / box volume.
double porosity(const simulation& sim);

/// The reference timestep dt = factor sqrt(m_min / k_n) for spheres of the
/// given smallest radius.
double reference_timestep(double radius_min, const contact_law& law, double factor = reference_timestep_factor);

}  // namespace crushprob::dem

#endif
