#ifndef CRUSHPROB_DEM_STRENGTH_DRAW_HPP
#define CRUSHPROB_DEM_STRENGTH_DRAW_HPP

/// \file
/// How the kernel gets a strength: a plain callable, so the kernel itself does
/// not depend on the library's strength models.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace crushprob::dem {

/// Returns a particle's strength [N] from its radius [m] and a uniform draw
/// in [0, 1) (the inverse-cdf method; a deterministic model ignores the draw).
using strength_draw = std::function<double(double radius_m, double uniform01)>;

/// Phi = sigma D^2 (the paper's Eq. 14 with D = 2R).
strength_draw characteristic_stress_strength(double sigma_pa);

/// The "strength" object of a scene file, read from a JSON file.
strength_draw strength_from_scene_file(const std::string& path);

/// One strength per radius, drawn in the given order from a seeded stream.
std::vector<double> draw_strengths(const strength_draw& draw, const std::vector<double>& radii, std::uint64_t seed);

}  // namespace crushprob::dem

#endif
