#ifndef CRUSHPROB_DEM_SIMULATION_HPP
#define CRUSHPROB_DEM_SIMULATION_HPP

/// \file
/// A small DEM kernel: spheres in a cuboid of six rigid planar walls.
///
/// Layout: particle data is structure-of-arrays; the neighbour list is a half
/// list (j > i) in compressed rows, built from a cell grid with a skin, and
/// the particles are re-sorted by cell at every rebuild so that neighbours are
/// near in memory. A step computes every pair's force into a per-pair slot and
/// then gathers per particle: no two threads write the same memory, and the
/// summation order does not depend on the number of threads, so a run gives
/// bit-identical results on 1 or 2 threads. The pair and particle loops also
/// exist as AVX2 / AVX-512 code chosen at run time, with the same bits
/// (run_settings::vector_loops, docs/dem.md).

#include "dem/contact_law.hpp"

#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace crushprob::dem {

/// A configuration the kernel refuses before taking a step. The message names
/// the parameter and its value.
class invalid_configuration : public std::invalid_argument {
public:
    using std::invalid_argument::invalid_argument;
};

/// A run that produced a non-finite value or an overlap no linear contact can
/// mean; the message says where and suggests the likely cause.
class simulation_diverged : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

struct particle_spec {
    std::int64_t id = 0;
    double radius = 0;  ///< m
    double x = 0, y = 0, z = 0;
    double vx = 0, vy = 0, vz = 0;
    double wx = 0, wy = 0, wz = 0;  ///< angular velocity [rad/s]
};

/// Walls 0..5 are x_min, x_max, y_min, y_max, z_min, z_max: axis-aligned planes
/// whose positions move with the given velocities (along their own axis).
struct box_walls {
    std::array<double, 6> position{};
    std::array<double, 6> velocity{};
};

enum wall_index : int { x_min = 0, x_max, y_min, y_max, z_min, z_max };

/// Instruction sets of the kernel's vector loops (docs/dem.md, "How it is
/// made fast"), in increasing order.
enum class vector_isa : int {
    portable = 0,  ///< plain C++ loops, any CPU
    avx2 = 1,      ///< x86-64 with AVX2: four pairs or particles at a time
    avx512 = 2,    ///< the same code with AVX-512VL's 32 vector registers
};

struct run_settings {
    double timestep = 0;  ///< s; see simulation::timestep_limit()
    double skin = 1e-4;   ///< m, Verlet skin of the neighbour list
    int threads = 1;      ///< OpenMP threads (1 when built without OpenMP)
    /// Only for tests of the divergence diagnosis: accept a timestep above
    /// the stability limit.
    bool allow_unstable_timestep = false;
    /// The widest vector loops the kernel may use; it takes the widest of
    /// them that the CPU has, at run time. Every choice gives the same bits
    /// (tested); `portable` forces the plain C++ loops.
    vector_isa vector_loops = vector_isa::avx512;
};

/// The reference timestep factor of the issue: dt = 0.12 sqrt(m_min / k_n)
/// with k_n the ball's normal stiffness (about 2e-7 s for Table 1).
constexpr double reference_timestep_factor = 0.12;
/// The kernel rejects dt above 0.3 sqrt(m_min / k_n). Why 0.3: velocity
/// Verlet is stable for omega dt < 2; a ball–ball contact of two springs in
/// series between the lightest spheres, with rotation coupled through the
/// shear spring, has omega^2 up to about 3.5 k_n / m, and a particle with
/// up to 12 such contacts about 21 k_n / m, which puts the limit near
/// 0.44 sqrt(m/k_n). 0.3 keeps a margin for the extra stiffness of walls.
constexpr double stability_timestep_factor = 0.3;

struct contact_record {
    std::int64_t i = 0, j = -1;  ///< particle ids; j = -1 for a wall contact
    int wall = 0;                ///< 0 ball–ball, 1..6 = wall_index + 1
    double normal_force = 0, tangential_force = 0, overlap = 0;
    double branch_x = 0, branch_y = 0, branch_z = 0;  ///< centre i -> centre j, or -> wall contact point
};

struct crush_event {
    std::int64_t step = 0;
    std::int64_t id = 0;
    double radius = 0, force = 0, strength = 0;
    double mean_max_force_active = 0;  ///< F_mean_max just before the crush
};

class simulation {
public:
    /// The shear spring of a neighbour pair: displacement of the pair's
    /// second member relative to its first [m].
    struct pair_history {
        double s[3];
    };
    /// A neighbour pair's contact force of the last evaluation. 64 bytes, one
    /// cache line: the vector pair loop writes it as two 32-byte stores, with
    /// the flag's word (in_contact and the padding) as 1 or 0.
    struct pair_result {
        double fx, fy, fz, cx, cy, cz, normal;
        std::uint8_t in_contact;
        std::uint8_t padding[7];
    };

    /// Everything the next step depends on, in the kernel's internal order
    /// (particles sorted by cell at the last neighbour-list build): a
    /// simulation restored from it with the same law and settings continues
    /// bit for bit as the one it was taken from. Strengths and the crush
    /// margin are not part of it (set_crushing after restoring).
    struct checkpoint {
        box_walls walls;
        std::int64_t steps = 0, builds = 0, crushed = 0;
        double radius_scale = 1, radius_scale_at_build = 1;
        std::vector<particle_spec> particles;  ///< current radii
        std::vector<double> reference_radius;  ///< radius = radius_scale * reference_radius
        std::vector<double> ax, ay, az, alx, aly, alz;  ///< damped accelerations of the last evaluation
        std::vector<double> max_normal_force;
        std::vector<double> x0, y0, z0;  ///< positions at the last neighbour-list build
        std::vector<std::uint32_t> pair_first, pair_j;  ///< half neighbour list, compressed rows
        std::vector<pair_history> history;
        std::vector<pair_result> result;
    };

    simulation(const std::vector<particle_spec>& particles, const box_walls& walls,
               const contact_law& law, const run_settings& settings);
    /// Restores a checkpoint; rejects (invalid_configuration) an inconsistent one.
    simulation(const checkpoint& state, const contact_law& law, const run_settings& settings);
    checkpoint save_checkpoint() const;

    /// Largest timestep accepted for these particles and this law.
    double timestep_limit() const;
    double timestep() const { return dt_; }
    static double mass_of(double radius, double density);

    void step();
    void run(std::int64_t steps);
    std::int64_t steps_taken() const { return steps_; }
    double time() const { return static_cast<double>(steps_) * dt_; }

    // --- changes between steps ---------------------------------------------
    void set_wall_velocity(int wall, double velocity);
    void set_contact_law(const contact_law& law);
    /// Radii become scale * their reference radii (sample preparation by
    /// radius expansion); masses follow with the density.
    void set_radius_scale(double scale);
    void zero_velocities();

    /// Crushing: a particle whose largest normal contact force reaches its
    /// strength is removed at once, if its centre is farther than `margin`
    /// from both z walls. Strengths are indexed by particle id (+inf = never
    /// crushes). The margin also defines the particles the statistics use.
    void set_crushing(const std::vector<double>& strength_by_id, double margin);
    /// Events since the last call.
    std::vector<crush_event> take_crush_events();
    std::int64_t crushed_count() const { return crushed_total_; }
    double crush_margin() const { return crush_margin_; }

    // --- read-only views (never change the state) --------------------------
    std::size_t size() const { return id_.size(); }
    std::int64_t id(std::size_t i) const { return id_[i]; }
    double radius(std::size_t i) const { return radius_[i]; }
    double x(std::size_t i) const { return x_[i]; }
    double y(std::size_t i) const { return y_[i]; }
    double z(std::size_t i) const { return z_[i]; }
    double vx(std::size_t i) const { return vx_[i]; }
    double vy(std::size_t i) const { return vy_[i]; }
    double vz(std::size_t i) const { return vz_[i]; }
    double wx(std::size_t i) const { return wx_[i]; }
    double wy(std::size_t i) const { return wy_[i]; }
    double wz(std::size_t i) const { return wz_[i]; }
    double mass(std::size_t i) const { return mass_[i]; }
    double max_normal_force(std::size_t i) const { return max_normal_force_[i]; }
    bool in_crush_zone(std::size_t i) const;
    const box_walls& walls() const { return walls_; }
    const contact_law& law() const { return law_; }
    std::vector<particle_spec> particles() const;
    std::int64_t neighbour_list_builds() const { return builds_; }
    /// False when every strength is infinite: then nothing can crush and
    /// run() takes its one-region path.
    bool crushing_enabled() const { return crushing_enabled_; }
    std::size_t neighbour_pairs() const { return pair_j_.size(); }
    /// The vector loops in use (run_settings::vector_loops and the CPU).
    vector_isa vector_loops() const { return isa_; }

    /// Mean of the two z-wall normal forces over the x–y cross-section [Pa],
    /// compression positive.
    double wall_stress_axial() const;
    /// Average stress tensor (1/V) sum over contacts of branch (x) force,
    /// wall contacts included with the arm to the contact point; V = box
    /// volume; compression positive. Row-major 3x3.
    std::array<double, 9> love_weber_stress() const;
    /// Mean of max_normal_force over particles in the crush zone.
    double mean_max_force_active() const;
    std::size_t active_count() const;
    /// 2 (ball–ball contacts) / particles.
    double coordination() const;
    /// Mean |unbalanced force| over particles / mean normal force over contacts.
    double unbalanced_ratio() const;
    /// Largest overlap / radius over all contacts.
    double max_overlap_ratio() const;
    double kinetic_energy() const;
    /// Energy stored in normal and shear springs (exact for spring-only laws).
    double elastic_energy() const;
    std::array<double, 3> momentum() const;
    std::vector<contact_record> contacts() const;
    double box_volume() const;

private:
    struct unstarted {};
    /// Validates and loads particles and walls; no neighbour list, no forces.
    simulation(const std::vector<particle_spec>& particles, const box_walls& walls, const contact_law& law,
               const run_settings& settings, unstarted);
    /// Applies `f` to every per-particle array, so that sorting and removal
    /// cannot forget one.
    template <class F>
    void for_each_particle_array(F&& f);

    void validate_settings() const;
    void index_second_members();
    void build_neighbour_list();
    struct pair_kernel;
    /// The pair loop over the current neighbour list (valid until a rebuild).
    pair_kernel pair_kernel_now(double shear_dt);
    void compute_forces(double shear_dt);
    struct particle_kernel;
    /// The kicks, drift and force gather on the current arrays (valid until a rebuild).
    particle_kernel particle_kernel_now();
    /// run() when no particle can crush: one OpenMP parallel region for all
    /// the steps, two barriers per step (docs/dem.md, "How it is made fast").
    void run_without_crushing(std::int64_t steps);
    bool needs_rebuild(double max_displacement2) const;
    [[noreturn]] void throw_too_deep() const;
    void gather(std::size_t i, double f[3], double t[3], double& max_normal) const;
    void add_wall_forces(std::size_t i, double& fx, double& fy, double& fz, double& fmax) const;
    void check_finite_or_throw() const;
    void handle_crushing();
    void remove_particles(const std::vector<std::size_t>& indices);
    double wall_normal_force(std::size_t i, int wall) const;

    contact_law law_;
    effective_contact k_;
    run_settings settings_;
    double dt_ = 0;
    box_walls walls_;

    // particles, structure of arrays
    std::vector<std::int64_t> id_;
    std::vector<double> reference_radius_, radius_, mass_, inv_mass_, inv_inertia_;
    std::vector<double> x_, y_, z_, vx_, vy_, vz_, wx_, wy_, wz_;
    std::vector<double> ax_, ay_, az_, alx_, aly_, alz_;  ///< damped accelerations
    std::vector<double> max_normal_force_;
    std::vector<double> strength_;
    // positions at the last neighbour build
    std::vector<double> x0_, y0_, z0_;
    double radius_scale_at_build_ = 1, radius_scale_ = 1, max_reference_radius_ = 0;

    // half neighbour list in compressed rows; j_first_/j_pairs_ list the
    // pairs in which a particle is the second member; pair_i_ is every
    // pair's first member (the pair loop runs over pairs, not rows).
    std::vector<std::uint32_t> pair_first_, pair_j_, pair_i_, j_first_, j_pairs_;
    // both lists of a particle in one, for the vector gather (index_second_members)
    std::vector<std::uint32_t> gather_first_, gather_slots_;
    // shear springs, one array per component (the vector pair loop loads
    // four pairs' x components at once)
    std::vector<double> shear_x_, shear_y_, shear_z_;
    std::vector<pair_result> result_;

    std::int64_t steps_ = 0, builds_ = 0, crushed_total_ = 0;
    vector_isa isa_ = vector_isa::portable;  ///< allowed by the settings and the CPU has it
    double crush_margin_ = 0;
    bool crushing_enabled_ = false;
    std::vector<crush_event> pending_events_;
};

}  // namespace crushprob::dem

#endif
