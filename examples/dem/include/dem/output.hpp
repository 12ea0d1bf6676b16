#ifndef CRUSHPROB_DEM_OUTPUT_HPP
#define CRUSHPROB_DEM_OUTPUT_HPP

/// \file
/// CSV tables and a binary state file. Every function here only reads the
/// simulation: writing output never changes a run.

#include "dem/simulation.hpp"

#include <string>

namespace crushprob::dem {

/// `id,radius_m,x_m,y_m,z_m,max_normal_force_N,active`
void write_particles_csv(const simulation& sim, const std::string& path);
/// `i,j,normal_force_N,tangential_force_N,overlap_m,branch_x_m,branch_y_m,branch_z_m,wall`
/// j = -1 and wall = 1..6 (x_min, x_max, y_min, y_max, z_min, z_max) for a wall contact.
void write_contacts_csv(const simulation& sim, const std::string& path);

/// Particles (ids, radii, positions, velocities) and walls; shear springs are
/// not saved, so a reloaded state starts with fresh tangential springs.
void save_state(const simulation& sim, const std::string& path);
struct saved_state {
    std::vector<particle_spec> particles;
    box_walls walls;
};
saved_state load_state(const std::string& path);

/// A LAMMPS data file (atom_style sphere) of the current state, for the
/// LAMMPS comparison deck.
void write_lammps_data(const simulation& sim, const std::string& path);

/// Throws simulation_diverged naming `what` if `value` is not finite: the
/// last guard before a number is written.
double finite_or_throw(double value, const char* what);

}  // namespace crushprob::dem

#endif
