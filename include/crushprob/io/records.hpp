#ifndef CRUSHPROB_IO_RECORDS_HPP
#define CRUSHPROB_IO_RECORDS_HPP

/// \file
/// The plain records the readers produce: one contact, one particle.

#include <array>
#include <cstdint>
#include <optional>

namespace crushprob {
namespace io {

/// Identifier of a particle (or, for a wall contact, of a wall) as written by
/// the DEM engine. Signed 64-bit so that LAMMPS `bigint` tags fit.
using particle_id = std::int64_t;

/// A vector in 3-D space [unit of the quantity it carries].
using vector3 = std::array<double, 3>;

/// One contact as read from a per-contact table or dump.
///
/// `normal_force` is the magnitude of the normal contact force [N], positive
/// when the contact pushes the two bodies apart. The optional members are
/// filled only when the file carries them.
struct contact_record {
    particle_id i = 0;       ///< first particle
    particle_id j = 0;       ///< second particle, or the wall id when `wall` is true
    double normal_force = 0; ///< normal force magnitude [N]
    std::optional<double> tangential_force;  ///< tangential force magnitude [N]
    /// tangential force acting on particle i [N], when the source has the vector
    std::optional<vector3> tangential_on_i;
    std::optional<vector3> branch;           ///< branch vector from i to j (or to the wall contact point) [m]
    std::optional<double> overlap;           ///< overlap of the two surfaces [m]
    bool wall = false;       ///< true when j names a wall, not a particle
};

/// One particle as read from a per-particle table or an atom dump.
struct particle_record {
    particle_id id = 0;      ///< identifier
    double radius = 0;       ///< radius [m]
    vector3 position{};      ///< centre [m]
    /// maximum normal contact force on the particle [N], when the file carries it
    std::optional<double> max_normal_force;
    /// the writer's own 0/1 `active` column, when it has one (the bundled
    /// kernel's); kept as read, the reduction applies its own region filter
    std::optional<bool> active_flag;
};

/// Axis-aligned box of a dump snapshot, with the periodicity of each axis
/// (needed to take the minimum image of a branch vector across a periodic face).
struct box_bounds {
    vector3 lower{};                 ///< lower corner [m]
    vector3 upper{};                 ///< upper corner [m]
    std::array<bool, 3> periodic{};  ///< true where the axis is periodic ("pp")
};

}  // namespace io
}  // namespace crushprob

#endif
