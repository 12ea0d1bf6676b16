#ifndef CRUSHPROB_DEM_OUTPUT_HPP
#define CRUSHPROB_DEM_OUTPUT_HPP

/// \file
/// CSV tables and a binary state file. Every function here only reads the
/// simulation: writing output never changes a run.

#include "dem/simulation.hpp"

#include <iosfwd>
#include <memory>
#include <string>

namespace crushprob::dem {

/// `id,radius_m,x_m,y_m,z_m,max_normal_force_N,active`
void write_particles_csv(const simulation& sim, const std::string& path);
/// `i,j,normal_force_N,tangential_force_N,overlap_m,branch_x_m,branch_y_m,branch_z_m,wall`
/// j = -1 and wall = 1..6 (x_min, x_max, y_min, y_max, z_min, z_max) for a wall contact.
void write_contacts_csv(const simulation& sim, const std::string& path);

/// Writes the simulation's checkpoint (state file format 2): particles in the
/// kernel's order, accelerations, the neighbour list with its shear springs
/// and last forces, walls and counters. A run restored from it continues bit
/// for bit as the one saved (test System.SaveAndRestoreContinuesBitForBit).
void save_state(const simulation& sim, const std::string& path);

/// Reads a state file into a simulation with this law and these settings
/// (the ones of the saved run, for an exact continuation). Format 2 restores
/// the checkpoint; format 1 (particles and walls only, as written before the
/// shear springs were saved) starts with fresh shear springs and recomputes
/// the forces, and says so on `note` if that is not null.
std::unique_ptr<simulation> load_state(const std::string& path, const contact_law& law,
                                       const run_settings& settings, std::ostream* note = nullptr);

/// A LAMMPS data file (atom_style sphere) of the current state, for the
/// LAMMPS comparison deck.
void write_lammps_data(const simulation& sim, const std::string& path);

/// Throws simulation_diverged naming `what` if `value` is not finite: the
/// last guard before a number is written.
double finite_or_throw(double value, const char* what);

}  // namespace crushprob::dem

#endif
