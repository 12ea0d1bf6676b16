#include "dem/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <numeric>
#include <sstream>
#include <utility>

#ifdef _OPENMP
#include <omp.h>
#endif

// The vector loops over pairs and particles are compiled for x86-64 with GCC
// or Clang through function target attributes and chosen at run time
// (docs/dem.md), so the default build stays portable. The pair loop has a
// 256-bit (AVX2, four pairs) and a 512-bit (AVX-512, eight pairs) version;
// the particle loop's 256-bit code is compiled twice, for AVX2 and for
// AVX-512VL, where the compiler has 32 vector registers instead of 16.
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define CRUSHPROB_DEM_AVX2 1
#include <immintrin.h>
#define CRUSHPROB_DEM_TARGET_AVX2 __attribute__((target("avx2")))
#define CRUSHPROB_DEM_TARGET_AVX512 __attribute__((target("avx2,avx512f,avx512vl")))
#define CRUSHPROB_DEM_VECTOR_BODY __attribute__((target("avx2"), always_inline)) inline
#else
#define CRUSHPROB_DEM_AVX2 0
#endif

namespace crushprob::dem {

namespace {

constexpr double pi = 3.14159265358979323846;
// An overlap this large means the linear contact no longer describes what
// happens; with the stable timestep and Table 1 it is never approached.
constexpr double diverged_overlap_ratio = 0.5;
// A sphere may start pressed into a wall (a prepared, loaded state), but an
// overlap the divergence check would flag is a configuration error.
constexpr double max_initial_wall_overlap_ratio = diverged_overlap_ratio;
// Marks a slot of the vector gather's list where the particle is the pair's
// second member.
constexpr std::uint32_t second_member_bit = std::uint32_t{1} << 31;

// The shortest decimal that reads back as the same double, so messages show
// 0.3 rather than 0.29999999999999999.
std::string format(double value) {
    for (int digits = 6; digits <= 17; ++digits) {
        std::ostringstream out;
        out.precision(digits);
        out << value;
        if (!std::isfinite(value) || std::stod(out.str()) == value) return out.str();
    }
    return std::to_string(value);
}

[[noreturn]] void reject(const std::string& parameter, const std::string& requirement,
                         const std::string& value) {
    throw invalid_configuration("crushprob-dem: parameter '" + parameter + "' " + requirement +
                                ", got " + value);
}

void require_positive(const std::string& parameter, double value) {
    if (!std::isfinite(value) || !(value > 0)) reject(parameter, "must be positive and finite", format(value));
}

void require_non_negative(const std::string& parameter, double value) {
    if (!std::isfinite(value) || value < 0)
        reject(parameter, "must be non-negative and finite", format(value));
}

void require_finite(const std::string& parameter, double value) {
    if (!std::isfinite(value)) reject(parameter, "must be finite", format(value));
}

void validate_law(const contact_law& law) {
    require_positive("ball_normal_stiffness", law.ball_normal_stiffness);
    require_positive("ball_shear_stiffness", law.ball_shear_stiffness);
    require_positive("wall_normal_stiffness", law.wall_normal_stiffness);
    require_positive("wall_shear_stiffness", law.wall_shear_stiffness);
    require_non_negative("ball_friction", law.ball_friction);
    require_non_negative("wall_friction", law.wall_friction);
    if (law.wall_friction != 0.0)
        reject("wall_friction", "must be 0 (friction on walls is not implemented)",
               format(law.wall_friction));
    require_positive("density", law.density);
    if (!std::isfinite(law.local_damping) || law.local_damping < 0 || law.local_damping >= 1)
        reject("local_damping", "must lie in [0, 1)", format(law.local_damping));
    require_non_negative("viscous_normal_rate", law.viscous_normal_rate);
    require_non_negative("viscous_tangential_rate", law.viscous_tangential_rate);
}

// An empty array (the accelerations before the first force evaluation, the
// build positions before the first build) stays empty.
template <class T>
void permute(std::vector<T>& data, const std::vector<std::uint32_t>& order) {
    if (data.empty()) return;
    std::vector<T> sorted(data.size());
    for (std::size_t k = 0; k < order.size(); ++k) sorted[k] = data[order[k]];
    data.swap(sorted);
}

template <class T>
void keep_only(std::vector<T>& data, const std::vector<std::uint8_t>& keep) {
    std::size_t out = 0;
    for (std::size_t k = 0; k < data.size(); ++k)
        if (keep[k]) data[out++] = data[k];
    data.resize(out);
}

// The local damping term alpha |F| sign(v), branch-free (the sign of a
// velocity component is unpredictable, and six mispredicted branches per
// particle per step showed in the profile): copysign and a mask, fewer
// instructions than converting (v > 0) - (v < 0) to a double; the same value
// for every v except NaN, which stops the run anyway.
int thread_number() {
#ifdef _OPENMP
    return omp_get_thread_num();
#else
    return 0;
#endif
}

int team_size() {
#ifdef _OPENMP
    return omp_get_num_threads();
#else
    return 1;
#endif
}

// The widest of the vector loops that the settings allow and the CPU has.
vector_isa choose_isa(vector_isa allowed) {
#if CRUSHPROB_DEM_AVX2
    if (allowed >= vector_isa::avx512 && __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl"))
        return vector_isa::avx512;
    if (allowed >= vector_isa::avx2 && __builtin_cpu_supports("avx2")) return vector_isa::avx2;
#else
    (void)allowed;
#endif
    return vector_isa::portable;
}

// Thread t of `threads` takes items [begin, end) of a loop over pairs or
// particles: an even split on multiples of eight, for the vector loops.
std::pair<std::size_t, std::size_t> split_range(std::size_t count, int t, int threads) {
    auto bound = [&](int k) {
        return k == threads ? count
                            : (count * static_cast<std::size_t>(k) / static_cast<std::size_t>(threads)) &
                                  ~std::size_t{7};
    };
    return {bound(t), bound(t + 1)};
}

double damping_term(double alpha, double force, double v) {
    const double term = std::copysign(alpha * std::fabs(force), v);
    return v != 0 ? term : 0.0;
}

}  // namespace

template <class F>
void simulation::for_each_particle_array(F&& f) {
    f(id_);
    for (std::vector<double>* data :
         {&reference_radius_, &radius_, &mass_, &inv_mass_, &inv_inertia_, &x_, &y_, &z_, &vx_, &vy_, &vz_, &wx_,
          &wy_, &wz_, &ax_, &ay_, &az_, &alx_, &aly_, &alz_, &max_normal_force_, &strength_, &x0_, &y0_, &z0_})
        f(*data);
}

double simulation::mass_of(double radius, double density) {
    return density * 4.0 / 3.0 * pi * radius * radius * radius;
}

simulation::simulation(const std::vector<particle_spec>& particles, const box_walls& walls,
                       const contact_law& law, const run_settings& settings)
    : simulation(particles, walls, law, settings, unstarted{}) {
    build_neighbour_list();
    compute_forces(0.0);
    check_finite_or_throw();
}

simulation::simulation(const checkpoint& state, const contact_law& law, const run_settings& settings)
    : simulation(state.particles, state.walls, law, settings, unstarted{}) {
    const std::size_t n = size();
    auto require_size = [&](const char* what, std::size_t got, std::size_t wanted) {
        if (got != wanted)
            reject(std::string("checkpoint ") + what, "must hold " + std::to_string(wanted) + " values",
                   std::to_string(got));
    };
    require_size("reference_radius", state.reference_radius.size(), n);
    for (const auto* v : {&state.ax, &state.ay, &state.az, &state.alx, &state.aly, &state.alz,
                          &state.max_normal_force, &state.x0, &state.y0, &state.z0})
        require_size("per-particle array", v->size(), n);
    require_size("pair_first", state.pair_first.size(), n + 1);
    const std::size_t pairs = state.pair_j.size();
    require_size("history", state.history.size(), pairs);
    require_size("result", state.result.size(), pairs);
    if (state.pair_first.front() != 0 || state.pair_first.back() != pairs)
        reject("checkpoint pair_first", "must run from 0 to the number of pairs " + std::to_string(pairs),
               std::to_string(state.pair_first.front()) + " .. " + std::to_string(state.pair_first.back()));
    for (std::size_t i = 0; i < n; ++i) {
        if (state.pair_first[i + 1] < state.pair_first[i])
            reject("checkpoint pair_first[" + std::to_string(i + 1) + "]", "must not decrease",
                   std::to_string(state.pair_first[i + 1]));
        for (std::uint32_t p = state.pair_first[i]; p < state.pair_first[i + 1]; ++p)
            if (state.pair_j[p] <= i || state.pair_j[p] >= n)
                reject("checkpoint pair_j[" + std::to_string(p) + "]",
                       "must name a later particle than " + std::to_string(i) + " (half list of " +
                           std::to_string(n) + " particles)",
                       std::to_string(state.pair_j[p]));
    }
    for (std::size_t i = 0; i < n; ++i) {
        const std::string name = "checkpoint particle " + std::to_string(id_[i]);
        require_positive(name + " reference radius", state.reference_radius[i]);
        for (const auto* v : {&state.x0, &state.y0, &state.z0}) require_finite(name + " build position", (*v)[i]);
        require_non_negative(name + " max normal force", state.max_normal_force[i]);
    }
    for (std::size_t p = 0; p < pairs; ++p)
        for (double v : state.history[p].s) require_finite("checkpoint shear spring of pair " + std::to_string(p), v);
    require_positive("checkpoint radius_scale", state.radius_scale);
    require_positive("checkpoint radius_scale_at_build", state.radius_scale_at_build);
    reference_radius_ = state.reference_radius;
    max_reference_radius_ = *std::max_element(reference_radius_.begin(), reference_radius_.end());
    set_radius_scale(state.radius_scale);
    for (std::size_t i = 0; i < n; ++i)
        if (radius_[i] != state.particles[i].radius)
            reject("checkpoint particle " + std::to_string(id_[i]) + " radius",
                   "must equal radius_scale * reference_radius = " + format(radius_[i]),
                   format(state.particles[i].radius));
    radius_scale_at_build_ = state.radius_scale_at_build;
    ax_ = state.ax, ay_ = state.ay, az_ = state.az;
    alx_ = state.alx, aly_ = state.aly, alz_ = state.alz;
    max_normal_force_ = state.max_normal_force;
    x0_ = state.x0, y0_ = state.y0, z0_ = state.z0;
    pair_first_ = state.pair_first, pair_j_ = state.pair_j;
    shear_x_.resize(pairs), shear_y_.resize(pairs), shear_z_.resize(pairs);
    for (std::size_t p = 0; p < pairs; ++p)
        shear_x_[p] = state.history[p].s[0], shear_y_[p] = state.history[p].s[1], shear_z_[p] = state.history[p].s[2];
    result_ = state.result;
    index_second_members();
    steps_ = state.steps, builds_ = state.builds, crushed_total_ = state.crushed;
    check_finite_or_throw();
}

simulation::checkpoint simulation::save_checkpoint() const {
    checkpoint state;
    state.walls = walls_;
    state.steps = steps_, state.builds = builds_, state.crushed = crushed_total_;
    state.radius_scale = radius_scale_, state.radius_scale_at_build = radius_scale_at_build_;
    state.particles = particles();
    state.reference_radius = reference_radius_;
    state.ax = ax_, state.ay = ay_, state.az = az_;
    state.alx = alx_, state.aly = aly_, state.alz = alz_;
    state.max_normal_force = max_normal_force_;
    state.x0 = x0_, state.y0 = y0_, state.z0 = z0_;
    state.pair_first = pair_first_, state.pair_j = pair_j_;
    state.history.resize(shear_x_.size());
    for (std::size_t p = 0; p < shear_x_.size(); ++p) state.history[p] = {{shear_x_[p], shear_y_[p], shear_z_[p]}};
    state.result = result_;
    return state;
}

simulation::simulation(const std::vector<particle_spec>& particles, const box_walls& walls,
                       const contact_law& law, const run_settings& settings, unstarted)
    : law_(law), k_(law), settings_(settings), dt_(settings.timestep), walls_(walls),
      isa_(choose_isa(settings.vector_loops)) {
    validate_law(law_);
    for (int w = 0; w < 6; ++w) {
        require_finite("wall position[" + std::to_string(w) + "]", walls_.position[w]);
        require_finite("wall velocity[" + std::to_string(w) + "]", walls_.velocity[w]);
    }
    for (int a = 0; a < 3; ++a)
        if (!(walls_.position[2 * a + 1] > walls_.position[2 * a]))
            reject("wall position[" + std::to_string(2 * a + 1) + "]",
                   "must exceed wall position[" + std::to_string(2 * a) + "] = " +
                       format(walls_.position[2 * a]),
                   format(walls_.position[2 * a + 1]));
    if (particles.empty()) reject("particles", "must not be empty", "0 particles");

    const std::size_t n = particles.size();
    id_.resize(n);
    reference_radius_.resize(n);
    x_.resize(n), y_.resize(n), z_.resize(n);
    vx_.resize(n), vy_.resize(n), vz_.resize(n);
    wx_.resize(n), wy_.resize(n), wz_.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        const particle_spec& p = particles[i];
        const std::string name = "particle " + std::to_string(p.id);
        require_positive(name + " radius", p.radius);
        const double c[3] = {p.x, p.y, p.z};
        const char* axis_name[3] = {"x", "y", "z"};
        for (int a = 0; a < 3; ++a) {
            require_finite(name + " " + axis_name[a], c[a]);
            const double lo = walls_.position[2 * a], hi = walls_.position[2 * a + 1];
            if (c[a] - lo < p.radius * (1 - max_initial_wall_overlap_ratio) ||
                hi - c[a] < p.radius * (1 - max_initial_wall_overlap_ratio))
                reject(name + " " + axis_name[a],
                       "must keep the sphere (radius " + format(p.radius) + ") inside the walls [" +
                           format(lo) + ", " + format(hi) + "]",
                       format(c[a]));
        }
        for (double v : {p.vx, p.vy, p.vz}) require_finite(name + " velocity", v);
        for (double v : {p.wx, p.wy, p.wz}) require_finite(name + " angular velocity", v);
        id_[i] = p.id;
        reference_radius_[i] = p.radius;
        x_[i] = p.x, y_[i] = p.y, z_[i] = p.z;
        vx_[i] = p.vx, vy_[i] = p.vy, vz_[i] = p.vz;
        wx_[i] = p.wx, wy_[i] = p.wy, wz_[i] = p.wz;
    }
    {
        std::vector<std::int64_t> ids = id_;
        std::sort(ids.begin(), ids.end());
        const auto dup = std::adjacent_find(ids.begin(), ids.end());
        if (dup != ids.end()) reject("particle id", "must be unique", std::to_string(*dup));
        if (ids.front() < 0 || ids.back() >= (std::int64_t{1} << 32))
            reject("particle id", "must lie in [0, 2^32)",
                   std::to_string(ids.front() < 0 ? ids.front() : ids.back()));
    }
    max_reference_radius_ = *std::max_element(reference_radius_.begin(), reference_radius_.end());
    radius_ = reference_radius_;
    mass_.resize(n), inv_mass_.resize(n), inv_inertia_.resize(n);
    set_radius_scale(1.0);
    validate_settings();

    ax_.assign(n, 0), ay_.assign(n, 0), az_.assign(n, 0);
    alx_.assign(n, 0), aly_.assign(n, 0), alz_.assign(n, 0);
    max_normal_force_.assign(n, 0);
    strength_.assign(n, std::numeric_limits<double>::infinity());
}

double simulation::timestep_limit() const {
    const double m_min = *std::min_element(mass_.begin(), mass_.end());
    const double k = std::max(law_.ball_normal_stiffness, law_.ball_shear_stiffness);
    return stability_timestep_factor * std::sqrt(m_min / k);
}

void simulation::validate_settings() const {
    require_positive("timestep", settings_.timestep);
    require_positive("skin", settings_.skin);
    if (settings_.threads < 1) reject("threads", "must be at least 1", std::to_string(settings_.threads));
    const double limit = timestep_limit();
    if (settings_.timestep > limit && !settings_.allow_unstable_timestep)
        reject("timestep",
               "must not exceed the stability limit " + format(limit) + " s (" +
                   format(stability_timestep_factor) + " sqrt(m_min/k_n))",
               format(settings_.timestep));
}

void simulation::set_wall_velocity(int wall, double velocity) {
    if (wall < 0 || wall > 5) reject("wall", "must be in 0..5", std::to_string(wall));
    require_finite("wall velocity[" + std::to_string(wall) + "]", velocity);
    walls_.velocity[wall] = velocity;
}

void simulation::set_contact_law(const contact_law& law) {
    validate_law(law);
    law_ = law;
    k_ = effective_contact(law);
    validate_settings();
}

void simulation::set_radius_scale(double scale) {
    require_positive("radius scale", scale);
    radius_scale_ = scale;
    for (std::size_t i = 0; i < radius_.size(); ++i) {
        radius_[i] = scale * reference_radius_[i];
        mass_[i] = mass_of(radius_[i], law_.density);
        inv_mass_[i] = 1.0 / mass_[i];
        inv_inertia_[i] = 1.0 / (0.4 * mass_[i] * radius_[i] * radius_[i]);
    }
    // Smaller spheres are lighter and lower the stable timestep.
    if (!ax_.empty()) validate_settings();
}

void simulation::zero_velocities() {
    std::fill(vx_.begin(), vx_.end(), 0.0), std::fill(vy_.begin(), vy_.end(), 0.0);
    std::fill(vz_.begin(), vz_.end(), 0.0), std::fill(wx_.begin(), wx_.end(), 0.0);
    std::fill(wy_.begin(), wy_.end(), 0.0), std::fill(wz_.begin(), wz_.end(), 0.0);
}

void simulation::set_crushing(const std::vector<double>& strength_by_id, double margin) {
    require_non_negative("crush margin", margin);
    for (std::size_t i = 0; i < size(); ++i) {
        if (id_[i] >= static_cast<std::int64_t>(strength_by_id.size()))
            reject("strengths", "must give a strength for every particle id (largest id " +
                                    std::to_string(*std::max_element(id_.begin(), id_.end())) + ")",
                   std::to_string(strength_by_id.size()) + " values");
        const double s = strength_by_id[static_cast<std::size_t>(id_[i])];
        if (std::isnan(s) || !(s > 0))
            reject("strength of particle " + std::to_string(id_[i]), "must be positive", format(s));
        strength_[i] = s;
    }
    crush_margin_ = margin;
    // All strengths infinite (no crushing, the statistics' margin only): skip
    // the per-step scan.
    crushing_enabled_ = std::any_of(strength_.begin(), strength_.end(), [](double v) { return std::isfinite(v); });
}

std::vector<crush_event> simulation::take_crush_events() {
    std::vector<crush_event> out;
    out.swap(pending_events_);
    return out;
}

bool simulation::in_crush_zone(std::size_t i) const {
    return z_[i] - walls_.position[z_min] > crush_margin_ &&
           walls_.position[z_max] - z_[i] > crush_margin_;
}

// ---------------------------------------------------------------------------
// neighbour list

void simulation::build_neighbour_list() {
    // The old list and its springs, in the indices before the re-sort below.
    const std::vector<std::uint32_t> old_first = std::move(pair_first_), old_j = std::move(pair_j_);
    const std::vector<double> old_x = std::move(shear_x_), old_y = std::move(shear_y_), old_z = std::move(shear_z_);

    const std::size_t n = size();
    const double r_max = *std::max_element(radius_.begin(), radius_.end());
    const double cell = 2 * r_max + settings_.skin;
    std::array<int, 3> cells{};
    std::array<double, 3> lo{};
    const std::vector<double>* coord[3] = {&x_, &y_, &z_};
    for (int a = 0; a < 3; ++a) {
        lo[a] = walls_.position[2 * a];
        const double length = walls_.position[2 * a + 1] - lo[a];
        cells[a] = std::max(1, static_cast<int>(std::floor(length / cell)));
    }
    std::array<double, 3> inv_cell{};
    for (int a = 0; a < 3; ++a)
        inv_cell[a] = cells[a] / (walls_.position[2 * a + 1] - walls_.position[2 * a]);
    auto cell_of = [&](std::size_t i, int a) {
        // Spheres may overlap a wall slightly, so a centre can sit a hair
        // outside the grid; they belong to the boundary cell.
        const int c = static_cast<int>(std::floor(((*coord[a])[i] - lo[a]) * inv_cell[a]));
        return std::min(std::max(c, 0), cells[a] - 1);
    };
    const std::size_t total_cells = static_cast<std::size_t>(cells[0]) * cells[1] * cells[2];
    std::vector<std::uint32_t> cell_index(n), cell_start(total_cells + 1, 0);
    for (std::size_t i = 0; i < n; ++i) {
        cell_index[i] = static_cast<std::uint32_t>(
            (static_cast<std::size_t>(cell_of(i, 2)) * cells[1] + cell_of(i, 1)) * cells[0] + cell_of(i, 0));
        ++cell_start[cell_index[i] + 1];
    }
    for (std::size_t c = 0; c < total_cells; ++c) cell_start[c + 1] += cell_start[c];

    // Sort particles by cell (counting sort, stable) so neighbours are close
    // in memory.
    std::vector<std::uint32_t> order(n);
    {
        std::vector<std::uint32_t> fill(cell_start.begin(), cell_start.end() - 1);
        for (std::size_t i = 0; i < n; ++i) order[fill[cell_index[i]]++] = static_cast<std::uint32_t>(i);
    }
    for_each_particle_array([&](auto& data) { permute(data, order); });
    permute(cell_index, order);

    // The pair search, row by row in parallel: each thread fills its own
    // buffer for its contiguous block of rows (schedule(static)), and the
    // blocks are then copied in row order, so the list is the same for any
    // number of threads.
    const int threads = settings_.threads;
    std::vector<std::vector<std::uint32_t>> thread_rows(static_cast<std::size_t>(threads));
    std::vector<std::uint32_t> row_length(n, 0);
    pair_first_.assign(n + 1, 0);
    const long long count = static_cast<long long>(n);
    const double skin = settings_.skin;
#pragma omp parallel num_threads(threads)
    {
        std::vector<std::uint32_t>& mine = thread_rows[static_cast<std::size_t>(thread_number())];
        std::size_t my_first_row = n;
#pragma omp for schedule(static)
        for (long long ii = 0; ii < count; ++ii) {
            const auto i = static_cast<std::size_t>(ii);
            if (my_first_row == n) my_first_row = i;
            const std::size_t row_start = mine.size();
            const int cx = static_cast<int>(cell_index[i] % cells[0]);
            const int cy = static_cast<int>((cell_index[i] / cells[0]) % cells[1]);
            const int cz = static_cast<int>(cell_index[i] / (static_cast<std::size_t>(cells[0]) * cells[1]));
            for (int dz = -1; dz <= 1; ++dz) {
                const int zc = cz + dz;
                if (zc < 0 || zc >= cells[2]) continue;
                for (int dy = -1; dy <= 1; ++dy) {
                    const int yc = cy + dy;
                    if (yc < 0 || yc >= cells[1]) continue;
                    for (int dx = -1; dx <= 1; ++dx) {
                        const int xc = cx + dx;
                        if (xc < 0 || xc >= cells[0]) continue;
                        const std::size_t c = (static_cast<std::size_t>(zc) * cells[1] + yc) * cells[0] + xc;
                        // Particles are sorted by cell: every j > i is in a
                        // cell at or after i's.
                        if (c < cell_index[i]) continue;
                        for (std::uint32_t j = std::max<std::uint32_t>(cell_start[c], static_cast<std::uint32_t>(i) + 1);
                             j < cell_start[c + 1]; ++j) {
                            const double ddx = x_[j] - x_[i], ddy = y_[j] - y_[i], ddz = z_[j] - z_[i];
                            const double reach = radius_[i] + radius_[j] + skin;
                            if (ddx * ddx + ddy * ddy + ddz * ddz < reach * reach) mine.push_back(j);
                        }
                    }
                }
            }
            // Ascending j inside a row keeps the memory walk forward.
            std::sort(mine.begin() + static_cast<std::ptrdiff_t>(row_start), mine.end());
            row_length[i] = static_cast<std::uint32_t>(mine.size() - row_start);
        }
#pragma omp single
        {
            for (std::size_t i = 0; i < n; ++i) pair_first_[i + 1] = pair_first_[i] + row_length[i];
            pair_j_.resize(pair_first_[n]);
        }
        if (!mine.empty()) std::copy(mine.begin(), mine.end(), pair_j_.begin() + pair_first_[my_first_row]);
    }

    const std::size_t pairs = pair_j_.size();
    index_second_members();
    shear_x_.assign(pairs, 0.0), shear_y_.assign(pairs, 0.0), shear_z_.assign(pairs, 0.0);
    // Every slot is written by the pair loop that follows every build
    // (run, step, compute_forces) before anything reads it: no serial fill.
    result_.resize(pairs);
    // Shear springs carried over: new pair (i, j) was (order[i], order[j])
    // before the sort; its spring is looked up in the old row of the smaller
    // of the two (rows are short) and turned round if the members swapped.
    // Springs that are exactly zero stay +0.
    if (!old_j.empty())
#pragma omp parallel for num_threads(threads) schedule(static)
        for (long long ii = 0; ii < count; ++ii) {
            const auto i = static_cast<std::size_t>(ii);
            const std::uint32_t oi = order[i];
            for (std::uint32_t p = pair_first_[i]; p < pair_first_[i + 1]; ++p) {
                const std::uint32_t oj = order[pair_j_[p]];
                const std::uint32_t a = std::min(oi, oj), b = std::max(oi, oj);
                for (std::uint32_t q = old_first[a]; q < old_first[a + 1]; ++q) {
                    if (old_j[q] != b) continue;
                    if (old_x[q] == 0 && old_y[q] == 0 && old_z[q] == 0) break;
                    const double orient = oi < oj ? 1.0 : -1.0;
                    shear_x_[p] = orient * old_x[q], shear_y_[p] = orient * old_y[q], shear_z_[p] = orient * old_z[q];
                    break;
                }
            }
        }

    x0_ = x_, y0_ = y_, z0_ = z_;
    radius_scale_at_build_ = radius_scale_;
    ++builds_;
}

void simulation::index_second_members() {
    const std::size_t n = size(), pairs = pair_j_.size();
    j_first_.assign(n + 1, 0);
    for (std::size_t p = 0; p < pairs; ++p) ++j_first_[pair_j_[p] + 1];
    for (std::size_t i = 0; i < n; ++i) j_first_[i + 1] += j_first_[i];
    j_pairs_.resize(pairs);
    pair_i_.resize(pairs);
    std::vector<std::uint32_t> fill(j_first_.begin(), j_first_.end() - 1);
    for (std::size_t i = 0; i < n; ++i)
        for (std::uint32_t p = pair_first_[i]; p < pair_first_[i + 1]; ++p) {
            j_pairs_[fill[pair_j_[p]]++] = p;
            pair_i_[p] = static_cast<std::uint32_t>(i);
        }
    // One list per particle for the vector gather: its row's slots, then
    // (high bit set) the slots where it is the second member, in the order
    // gather() sums them; one short loop per particle instead of two.
    if (pairs >= (std::size_t{1} << 31))
        reject("neighbour pairs", "must be fewer than 2^31", std::to_string(pairs));
    gather_first_.resize(n + 1);
    gather_slots_.resize(2 * pairs);
    for (std::size_t i = 0; i <= n; ++i) gather_first_[i] = pair_first_[i] + j_first_[i];
    for (std::size_t i = 0; i < n; ++i) {
        std::uint32_t e = gather_first_[i];
        for (std::uint32_t p = pair_first_[i]; p < pair_first_[i + 1]; ++p) gather_slots_[e++] = p;
        for (std::uint32_t k = j_first_[i]; k < j_first_[i + 1]; ++k) gather_slots_[e++] = j_pairs_[k] | second_member_bit;
    }
}

// ---------------------------------------------------------------------------
// forces

double simulation::wall_normal_force(std::size_t i, int wall) const {
    const int axis = wall / 2;
    const double c = axis == 0 ? x_[i] : (axis == 1 ? y_[i] : z_[i]);
    const double v = axis == 0 ? vx_[i] : (axis == 1 ? vy_[i] : vz_[i]);
    const bool low = (wall % 2) == 0;
    const double gap = low ? c - walls_.position[wall] : walls_.position[wall] - c;
    const double overlap = radius_[i] - gap;
    if (overlap <= 0) return 0.0;
    const double approach = low ? walls_.velocity[wall] - v : v - walls_.velocity[wall];
    return k_.wall_normal * overlap + mass_[i] * k_.viscous_normal_rate * approach;
}

void simulation::gather(std::size_t i, double f[3], double t[3], double& max_normal) const {
    // Raw pointers: the compiler cannot prove that the vectors' buffers do
    // not alias each other and would otherwise reload them every iteration.
    const pair_result* __restrict result = result_.data();
    const std::uint32_t* __restrict j_pairs = j_pairs_.data();
    double fx = 0, fy = 0, fz = 0, cx = 0, cy = 0, cz = 0, fmax = 0;
    // Open pairs hold zeros (see compute_forces), so no test is needed here.
    for (std::uint32_t p = pair_first_[i], end = pair_first_[i + 1]; p < end; ++p) {
        const pair_result& r = result[p];
        fx += r.fx, fy += r.fy, fz += r.fz;
        cx += r.cx, cy += r.cy, cz += r.cz;
        fmax = std::max(fmax, r.normal);
    }
    for (std::uint32_t k = j_first_[i], end = j_first_[i + 1]; k < end; ++k) {
        const pair_result& r = result[j_pairs[k]];
        fx -= r.fx, fy -= r.fy, fz -= r.fz;
        cx += r.cx, cy += r.cy, cz += r.cz;
        fmax = std::max(fmax, r.normal);
    }
    add_wall_forces(i, fx, fy, fz, fmax);
    const double radius = radius_[i];
    f[0] = fx, f[1] = fy, f[2] = fz;
    t[0] = radius * cx, t[1] = radius * cy, t[2] = radius * cz;
    max_normal = fmax;
}

void simulation::add_wall_forces(std::size_t i, double& fx, double& fy, double& fz, double& fmax) const {
    // Most particles touch no wall, so test the gap before anything else.
    const double radius = radius_[i];
    const double centre[3] = {x_[i], y_[i], z_[i]};
    double* force[3] = {&fx, &fy, &fz};
    for (int axis = 0; axis < 3; ++axis) {
        if (centre[axis] - walls_.position[2 * axis] < radius) {
            const double fn = wall_normal_force(i, 2 * axis);
            *force[axis] += fn;
            fmax = std::max(fmax, fn);
        }
        if (walls_.position[2 * axis + 1] - centre[axis] < radius) {
            const double fn = wall_normal_force(i, 2 * axis + 1);
            *force[axis] -= fn;
            fmax = std::max(fmax, fn);
        }
    }
}

// The pair loop's inputs and outputs as raw pointers: the compiler cannot
// prove that the vectors' buffers do not alias each other and would
// otherwise reload them every iteration. Valid until the next rebuild.
//
// The loop runs over pairs (not rows), so that four or eight consecutive pairs can be
// computed at once by the vector loops; every pair writes only its own slots,
// so any split of the pairs between threads gives the same bits.
struct simulation::pair_kernel {
    const double* __restrict x;
    const double* __restrict y;
    const double* __restrict z;
    const double* __restrict vx;
    const double* __restrict vy;
    const double* __restrict vz;
    const double* __restrict wx;
    const double* __restrict wy;
    const double* __restrict wz;
    const double* __restrict rad;
    const double* __restrict mass;
    const std::uint32_t* __restrict is;
    const std::uint32_t* __restrict js;
    double* __restrict hx;
    double* __restrict hy;
    double* __restrict hz;
    pair_result* __restrict result;
    effective_contact k;
    bool viscous;
    vector_isa isa;
    double shear_dt;

    // Pair p's force into its slot; true if the overlap is too deep for the
    // linear contact.
    [[gnu::always_inline]] bool pair(std::size_t p) const {
        const std::uint32_t i = is[p], j = js[p];
        const double ri = rad[i], rj = rad[j];
        const double dx = x[j] - x[i], dy = y[j] - y[i], dz = z[j] - z[i];
        const double rsum = ri + rj;
        const double d2 = dx * dx + dy * dy + dz * dz;
        pair_result& out = result[p];
        if (d2 >= rsum * rsum) {
            // A contact that opens forgets its shear spring, and an open
            // pair's slot holds zeros, so the gather sums it without a
            // (mispredicted) branch.
            hx[p] = hy[p] = hz[p] = 0.0;
            out = pair_result{};
            return false;
        }
        const double dist = std::sqrt(d2);
        const double inv = 1.0 / dist;
        contact_kinematics c;
        c.nx = dx * inv, c.ny = dy * inv, c.nz = dz * inv;
        c.overlap = rsum - dist;
        const bool too_deep = c.overlap > diverged_overlap_ratio * std::min(ri, rj);
        const double sx = ri * wx[i] + rj * wx[j];
        const double sy = ri * wy[i] + rj * wy[j];
        const double sz = ri * wz[i] + rj * wz[j];
        c.vx = vx[j] - vx[i] - (sy * c.nz - sz * c.ny);
        c.vy = vy[j] - vy[i] - (sz * c.nx - sx * c.nz);
        c.vz = vz[j] - vz[i] - (sx * c.ny - sy * c.nx);
        c.reduced_mass = viscous ? mass[i] * mass[j] / (mass[i] + mass[j]) : 0.0;
        c.dt = shear_dt;
        double s[3] = {hx[p], hy[p], hz[p]};
        const contact_force f = ball_contact(k, c, s);
        hx[p] = s[0], hy[p] = s[1], hz[p] = s[2];
        out = pair_result{};
        out.fx = f.fx, out.fy = f.fy, out.fz = f.fz;
        out.cx = f.cx, out.cy = f.cy, out.cz = f.cz;
        out.normal = f.normal;
        out.in_contact = 1;
        return too_deep;
    }

#if CRUSHPROB_DEM_AVX2
    CRUSHPROB_DEM_VECTOR_BODY bool pairs_vector(std::size_t begin, std::size_t end) const;
    CRUSHPROB_DEM_TARGET_AVX2 bool pairs_avx2(std::size_t begin, std::size_t end) const;
    CRUSHPROB_DEM_TARGET_AVX512 bool pairs_avx512(std::size_t begin, std::size_t end) const;
#endif

    // Pairs [begin, end); true if an overlap is too deep.
    [[gnu::always_inline]] bool pairs(std::size_t begin, std::size_t end) const {
#if CRUSHPROB_DEM_AVX2
        if (isa == vector_isa::avx512) return pairs_avx512(begin, end);
        if (isa == vector_isa::avx2) return pairs_avx2(begin, end);
#endif
        bool too_deep = false;
        for (std::size_t p = begin; p < end; ++p)
            if (pair(p)) too_deep = true;
        return too_deep;
    }
};

#if CRUSHPROB_DEM_AVX2
namespace {
// Four pairs at once: the same operations in the same order as pair() and
// ball_contact(), lane by lane (no FMA: target "avx2" alone does not
// contract a * b + c), so the same bits. The branches of the scalar code
// become blends; the two rare ones (the exact rescale of a shear spring
// whose normal turned by more than 1e-2 rad, and sliding) are computed only
// when a lane in contact needs them.
#define CRUSHPROB_DEM_AVX2_FN __attribute__((target("avx2"), always_inline)) inline
// base[index[0..3]]
CRUSHPROB_DEM_AVX2_FN __m256d load4(const double* base, const std::uint32_t* index) {
    return _mm256_set_pd(base[index[3]], base[index[2]], base[index[1]], base[index[0]]);
}
// mask ? a : b
CRUSHPROB_DEM_AVX2_FN __m256d select4(__m256d mask, __m256d a, __m256d b) { return _mm256_blendv_pd(b, a, mask); }
CRUSHPROB_DEM_AVX2_FN __m256d dot4(__m256d ax, __m256d ay, __m256d az, __m256d bx, __m256d by, __m256d bz) {
    return _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(ax, bx), _mm256_mul_pd(ay, by)), _mm256_mul_pd(az, bz));
}
// Rows a, b, c, d (one quantity each, four pairs) into four records of four.
CRUSHPROB_DEM_AVX2_FN void transpose4(__m256d a, __m256d b, __m256d c, __m256d d, __m256d out[4]) {
    const __m256d ab_lo = _mm256_unpacklo_pd(a, b), ab_hi = _mm256_unpackhi_pd(a, b);
    const __m256d cd_lo = _mm256_unpacklo_pd(c, d), cd_hi = _mm256_unpackhi_pd(c, d);
    out[0] = _mm256_permute2f128_pd(ab_lo, cd_lo, 0x20);
    out[1] = _mm256_permute2f128_pd(ab_hi, cd_hi, 0x20);
    out[2] = _mm256_permute2f128_pd(ab_lo, cd_lo, 0x31);
    out[3] = _mm256_permute2f128_pd(ab_hi, cd_hi, 0x31);
}
#undef CRUSHPROB_DEM_AVX2_FN
}  // namespace

CRUSHPROB_DEM_VECTOR_BODY bool simulation::pair_kernel::pairs_vector(std::size_t begin, std::size_t end) const {
    static_assert(sizeof(pair_result) == 8 * sizeof(double) && offsetof(pair_result, in_contact) == 7 * sizeof(double),
                  "pair_result is written as two rows of four doubles");
    // The members as local restrict pointers: the stores below could
    // otherwise alias *this, and every pointer would be reloaded.
    const double* __restrict x = this->x;
    const double* __restrict y = this->y;
    const double* __restrict z = this->z;
    const double* __restrict vx = this->vx;
    const double* __restrict vy = this->vy;
    const double* __restrict vz = this->vz;
    const double* __restrict wx = this->wx;
    const double* __restrict wy = this->wy;
    const double* __restrict wz = this->wz;
    const double* __restrict rad = this->rad;
    const double* __restrict mass = this->mass;
    const std::uint32_t* __restrict is = this->is;
    const std::uint32_t* __restrict js = this->js;
    double* __restrict hx = this->hx;
    double* __restrict hy = this->hy;
    double* __restrict hz = this->hz;
    pair_result* __restrict result = this->result;
    const bool viscous = this->viscous;
    const __m256d zero = _mm256_setzero_pd(), one = _mm256_set1_pd(1.0), half = _mm256_set1_pd(0.5);
    const __m256d sign_bit = _mm256_set1_pd(-0.0);
    // in_contact = 1 and zero padding, as the bits of the record's last double
    const __m256d flag_bits = _mm256_castsi256_pd(_mm256_set1_epi64x(1));
    const __m256d ratio = _mm256_set1_pd(diverged_overlap_ratio), small_turn = _mm256_set1_pd(1e-4);
    const __m256d kn = _mm256_set1_pd(k.ball_normal), ks = _mm256_set1_pd(k.ball_shear);
    const __m256d mu = _mm256_set1_pd(k.ball_friction);
    const __m256d gn = _mm256_set1_pd(k.viscous_normal_rate), gt = _mm256_set1_pd(k.viscous_tangential_rate);
    const __m256d dt = _mm256_set1_pd(shear_dt);
    __m256d deep = zero;
    std::size_t p = begin;
    for (; p + 4 <= end; p += 4) {
        const __m256d ri = load4(rad, is + p), rj = load4(rad, js + p);
        const __m256d dx = _mm256_sub_pd(load4(x, js + p), load4(x, is + p));
        const __m256d dy = _mm256_sub_pd(load4(y, js + p), load4(y, is + p));
        const __m256d dz = _mm256_sub_pd(load4(z, js + p), load4(z, is + p));
        const __m256d rsum = _mm256_add_pd(ri, rj);
        const __m256d d2 = dot4(dx, dy, dz, dx, dy, dz);
        // !(d2 >= rsum^2), as the scalar test (a NaN counts as a contact)
        const __m256d contact = _mm256_cmp_pd(d2, _mm256_mul_pd(rsum, rsum), _CMP_NGE_UQ);
        pair_result* out = result + p;
        if (_mm256_movemask_pd(contact) == 0) {
            _mm256_storeu_pd(hx + p, zero), _mm256_storeu_pd(hy + p, zero), _mm256_storeu_pd(hz + p, zero);
            for (int l = 0; l < 4; ++l) {
                _mm256_storeu_pd(reinterpret_cast<double*>(out + l), zero);
                _mm256_storeu_pd(reinterpret_cast<double*>(out + l) + 4, zero);
            }
            continue;
        }
        const __m256d dist = _mm256_sqrt_pd(d2);
        const __m256d inv = _mm256_div_pd(one, dist);
        const __m256d nx = _mm256_mul_pd(dx, inv), ny = _mm256_mul_pd(dy, inv), nz = _mm256_mul_pd(dz, inv);
        const __m256d overlap = _mm256_sub_pd(rsum, dist);
        deep = _mm256_or_pd(
            deep, _mm256_and_pd(contact, _mm256_cmp_pd(overlap, _mm256_mul_pd(ratio, _mm256_min_pd(rj, ri)),
                                                       _CMP_GT_OQ)));
        const __m256d sx = _mm256_add_pd(_mm256_mul_pd(ri, load4(wx, is + p)), _mm256_mul_pd(rj, load4(wx, js + p)));
        const __m256d sy = _mm256_add_pd(_mm256_mul_pd(ri, load4(wy, is + p)), _mm256_mul_pd(rj, load4(wy, js + p)));
        const __m256d sz = _mm256_add_pd(_mm256_mul_pd(ri, load4(wz, is + p)), _mm256_mul_pd(rj, load4(wz, js + p)));
        const __m256d cvx = _mm256_sub_pd(_mm256_sub_pd(load4(vx, js + p), load4(vx, is + p)),
                                          _mm256_sub_pd(_mm256_mul_pd(sy, nz), _mm256_mul_pd(sz, ny)));
        const __m256d cvy = _mm256_sub_pd(_mm256_sub_pd(load4(vy, js + p), load4(vy, is + p)),
                                          _mm256_sub_pd(_mm256_mul_pd(sz, nx), _mm256_mul_pd(sx, nz)));
        const __m256d cvz = _mm256_sub_pd(_mm256_sub_pd(load4(vz, js + p), load4(vz, is + p)),
                                          _mm256_sub_pd(_mm256_mul_pd(sx, ny), _mm256_mul_pd(sy, nx)));
        __m256d reduced_mass = zero;
        if (viscous) {
            const __m256d mi = load4(mass, is + p), mj = load4(mass, js + p);
            reduced_mass = _mm256_div_pd(_mm256_mul_pd(mi, mj), _mm256_add_pd(mi, mj));
        }
        // ball_contact()
        const __m256d vn = dot4(cvx, cvy, cvz, nx, ny, nz);
        const __m256d vtx = _mm256_sub_pd(cvx, _mm256_mul_pd(vn, nx));
        const __m256d vty = _mm256_sub_pd(cvy, _mm256_mul_pd(vn, ny));
        const __m256d vtz = _mm256_sub_pd(cvz, _mm256_mul_pd(vn, nz));
        const __m256d normal =
            _mm256_sub_pd(_mm256_mul_pd(kn, overlap), _mm256_mul_pd(_mm256_mul_pd(reduced_mass, gn), vn));
        __m256d hsx = _mm256_loadu_pd(hx + p), hsy = _mm256_loadu_pd(hy + p), hsz = _mm256_loadu_pd(hz + p);
        {
            const __m256d sn = dot4(hsx, hsy, hsz, nx, ny, nz);
            const __m256d turned = _mm256_cmp_pd(sn, zero, _CMP_NEQ_UQ);
            const __m256d before = dot4(hsx, hsy, hsz, hsx, hsy, hsz);
            const __m256d px = _mm256_sub_pd(hsx, _mm256_mul_pd(sn, nx));
            const __m256d py = _mm256_sub_pd(hsy, _mm256_mul_pd(sn, ny));
            const __m256d pz = _mm256_sub_pd(hsz, _mm256_mul_pd(sn, nz));
            const __m256d lost = _mm256_mul_pd(sn, sn);
            const __m256d slight = _mm256_cmp_pd(lost, _mm256_mul_pd(small_turn, before), _CMP_LT_OQ);
            const __m256d keep = _mm256_add_pd(one, _mm256_div_pd(_mm256_mul_pd(half, lost), before));
            __m256d qx = _mm256_mul_pd(px, keep), qy = _mm256_mul_pd(py, keep), qz = _mm256_mul_pd(pz, keep);
            const __m256d exact = _mm256_andnot_pd(slight, _mm256_and_pd(turned, contact));
            if (_mm256_movemask_pd(exact) != 0) {
                const __m256d after = dot4(px, py, pz, px, py, pz);
                const __m256d keep_exact = _mm256_sqrt_pd(_mm256_div_pd(before, after));
                const __m256d positive = _mm256_cmp_pd(after, zero, _CMP_GT_OQ);
                qx = select4(slight, qx, select4(positive, _mm256_mul_pd(px, keep_exact), px));
                qy = select4(slight, qy, select4(positive, _mm256_mul_pd(py, keep_exact), py));
                qz = select4(slight, qz, select4(positive, _mm256_mul_pd(pz, keep_exact), pz));
            }
            hsx = select4(turned, qx, hsx), hsy = select4(turned, qy, hsy), hsz = select4(turned, qz, hsz);
        }
        hsx = _mm256_add_pd(hsx, _mm256_mul_pd(vtx, dt));
        hsy = _mm256_add_pd(hsy, _mm256_mul_pd(vty, dt));
        hsz = _mm256_add_pd(hsz, _mm256_mul_pd(vtz, dt));
        const __m256d dashpot = _mm256_mul_pd(reduced_mass, gt);
        __m256d ftx = _mm256_add_pd(_mm256_mul_pd(ks, hsx), _mm256_mul_pd(dashpot, vtx));
        __m256d fty = _mm256_add_pd(_mm256_mul_pd(ks, hsy), _mm256_mul_pd(dashpot, vty));
        __m256d ftz = _mm256_add_pd(_mm256_mul_pd(ks, hsz), _mm256_mul_pd(dashpot, vtz));
        const __m256d limit = _mm256_mul_pd(mu, _mm256_andnot_pd(sign_bit, normal));
        const __m256d ft2 = dot4(ftx, fty, ftz, ftx, fty, ftz);
        const __m256d sliding = _mm256_cmp_pd(ft2, _mm256_mul_pd(limit, limit), _CMP_GT_OQ);
        if (_mm256_movemask_pd(_mm256_and_pd(sliding, contact)) != 0) {
            const __m256d scale = _mm256_div_pd(limit, _mm256_sqrt_pd(ft2));
            const __m256d cx = _mm256_mul_pd(ftx, scale), cy = _mm256_mul_pd(fty, scale),
                          cz = _mm256_mul_pd(ftz, scale);
            hsx = select4(sliding, _mm256_div_pd(_mm256_sub_pd(cx, _mm256_mul_pd(dashpot, vtx)), ks), hsx);
            hsy = select4(sliding, _mm256_div_pd(_mm256_sub_pd(cy, _mm256_mul_pd(dashpot, vty)), ks), hsy);
            hsz = select4(sliding, _mm256_div_pd(_mm256_sub_pd(cz, _mm256_mul_pd(dashpot, vtz)), ks), hsz);
            ftx = select4(sliding, cx, ftx), fty = select4(sliding, cy, fty), ftz = select4(sliding, cz, ftz);
        }
        // open pairs: spring and slot to zero
        _mm256_storeu_pd(hx + p, _mm256_and_pd(contact, hsx));
        _mm256_storeu_pd(hy + p, _mm256_and_pd(contact, hsy));
        _mm256_storeu_pd(hz + p, _mm256_and_pd(contact, hsz));
        const __m256d minus_normal = _mm256_xor_pd(normal, sign_bit);
        const __m256d fx = _mm256_add_pd(_mm256_mul_pd(minus_normal, nx), ftx);
        const __m256d fy = _mm256_add_pd(_mm256_mul_pd(minus_normal, ny), fty);
        const __m256d fz = _mm256_add_pd(_mm256_mul_pd(minus_normal, nz), ftz);
        const __m256d cx = _mm256_sub_pd(_mm256_mul_pd(ny, ftz), _mm256_mul_pd(nz, fty));
        const __m256d cy = _mm256_sub_pd(_mm256_mul_pd(nz, ftx), _mm256_mul_pd(nx, ftz));
        const __m256d cz = _mm256_sub_pd(_mm256_mul_pd(nx, fty), _mm256_mul_pd(ny, ftx));
        __m256d first[4], second[4];
        transpose4(_mm256_and_pd(contact, fx), _mm256_and_pd(contact, fy), _mm256_and_pd(contact, fz),
                   _mm256_and_pd(contact, cx), first);
        transpose4(_mm256_and_pd(contact, cy), _mm256_and_pd(contact, cz), _mm256_and_pd(contact, normal),
                   _mm256_and_pd(contact, flag_bits), second);
        for (int l = 0; l < 4; ++l) {
            _mm256_storeu_pd(reinterpret_cast<double*>(out + l), first[l]);
            _mm256_storeu_pd(reinterpret_cast<double*>(out + l) + 4, second[l]);
        }
    }
    bool too_deep = _mm256_movemask_pd(deep) != 0;
    for (; p < end; ++p)
        if (pair(p)) too_deep = true;
    return too_deep;
}

CRUSHPROB_DEM_TARGET_AVX2 bool simulation::pair_kernel::pairs_avx2(std::size_t begin, std::size_t end) const {
    return pairs_vector(begin, end);
}
// The pair loop eight pairs at a time in 512-bit registers: the same
// operations in the same order as pair() lane by lane (so the same bits);
// masks live in mask registers. Results are written through the 256-bit
// transpose, four pairs at a time.
#define CRUSHPROB_DEM_AVX512_FN __attribute__((target("avx2,avx512f,avx512vl"), always_inline)) inline
namespace {
CRUSHPROB_DEM_AVX512_FN __m512d load8(const double* base, const std::uint32_t* index) {
    return _mm512_set_pd(base[index[7]], base[index[6]], base[index[5]], base[index[4]], base[index[3]],
                         base[index[2]], base[index[1]], base[index[0]]);
}
CRUSHPROB_DEM_AVX512_FN __m512d dot8(__m512d ax, __m512d ay, __m512d az, __m512d bx, __m512d by, __m512d bz) {
    return _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(ax, bx), _mm512_mul_pd(ay, by)), _mm512_mul_pd(az, bz));
}
// sqrt, min and the two halves in their zero-masked forms with every lane
// on: the same instructions, but GCC 12 flags the plain intrinsics'
// undefined pass-through operand as maybe-uninitialized.
CRUSHPROB_DEM_AVX512_FN __m512d sqrt8(__m512d a) { return _mm512_maskz_sqrt_pd(0xFF, a); }
CRUSHPROB_DEM_AVX512_FN __m512d min8(__m512d a, __m512d b) { return _mm512_maskz_min_pd(0xFF, a, b); }
CRUSHPROB_DEM_AVX512_FN __m256d lower4(__m512d a) { return _mm512_maskz_extractf64x4_pd(0xF, a, 0); }
CRUSHPROB_DEM_AVX512_FN __m256d upper4(__m512d a) { return _mm512_maskz_extractf64x4_pd(0xF, a, 1); }
// -a, exactly (the sign bit flipped; _mm512_xor_pd would need AVX-512DQ)
CRUSHPROB_DEM_AVX512_FN __m512d negate8(__m512d a) {
    return _mm512_castsi512_pd(_mm512_xor_si512(_mm512_castpd_si512(a), _mm512_set1_epi64(INT64_MIN)));
}
}  // namespace

CRUSHPROB_DEM_TARGET_AVX512 bool simulation::pair_kernel::pairs_avx512(std::size_t begin, std::size_t end) const {
    const double* __restrict x = this->x;
    const double* __restrict y = this->y;
    const double* __restrict z = this->z;
    const double* __restrict vx = this->vx;
    const double* __restrict vy = this->vy;
    const double* __restrict vz = this->vz;
    const double* __restrict wx = this->wx;
    const double* __restrict wy = this->wy;
    const double* __restrict wz = this->wz;
    const double* __restrict rad = this->rad;
    const double* __restrict mass = this->mass;
    const std::uint32_t* __restrict is = this->is;
    const std::uint32_t* __restrict js = this->js;
    double* __restrict hx = this->hx;
    double* __restrict hy = this->hy;
    double* __restrict hz = this->hz;
    pair_result* __restrict result = this->result;
    const bool viscous = this->viscous;
    const __m512d zero = _mm512_setzero_pd(), one = _mm512_set1_pd(1.0), half = _mm512_set1_pd(0.5);
    const __m256d flag_bits = _mm256_castsi256_pd(_mm256_set1_epi64x(1));
    const __m512d ratio = _mm512_set1_pd(diverged_overlap_ratio), small_turn = _mm512_set1_pd(1e-4);
    const __m512d kn = _mm512_set1_pd(k.ball_normal), ks = _mm512_set1_pd(k.ball_shear);
    const __m512d mu = _mm512_set1_pd(k.ball_friction);
    const __m512d gn = _mm512_set1_pd(k.viscous_normal_rate), gt = _mm512_set1_pd(k.viscous_tangential_rate);
    const __m512d dt = _mm512_set1_pd(shear_dt);
    __mmask8 deep = 0;
    std::size_t p = begin;
    for (; p + 8 <= end; p += 8) {
        const __m512d ri = load8(rad, is + p), rj = load8(rad, js + p);
        const __m512d dx = _mm512_sub_pd(load8(x, js + p), load8(x, is + p));
        const __m512d dy = _mm512_sub_pd(load8(y, js + p), load8(y, is + p));
        const __m512d dz = _mm512_sub_pd(load8(z, js + p), load8(z, is + p));
        const __m512d rsum = _mm512_add_pd(ri, rj);
        const __m512d d2 = dot8(dx, dy, dz, dx, dy, dz);
        const __mmask8 contact = _mm512_cmp_pd_mask(d2, _mm512_mul_pd(rsum, rsum), _CMP_NGE_UQ);
        pair_result* out = result + p;
        if (contact == 0) {
            _mm512_storeu_pd(hx + p, zero), _mm512_storeu_pd(hy + p, zero), _mm512_storeu_pd(hz + p, zero);
            for (int l = 0; l < 8; ++l) {
                _mm256_storeu_pd(reinterpret_cast<double*>(out + l), _mm256_setzero_pd());
                _mm256_storeu_pd(reinterpret_cast<double*>(out + l) + 4, _mm256_setzero_pd());
            }
            continue;
        }
        const __m512d dist = sqrt8(d2);
        const __m512d inv = _mm512_div_pd(one, dist);
        const __m512d nx = _mm512_mul_pd(dx, inv), ny = _mm512_mul_pd(dy, inv), nz = _mm512_mul_pd(dz, inv);
        const __m512d overlap = _mm512_sub_pd(rsum, dist);
        deep |= _mm512_mask_cmp_pd_mask(contact, overlap, _mm512_mul_pd(ratio, min8(rj, ri)), _CMP_GT_OQ);
        const __m512d sx = _mm512_add_pd(_mm512_mul_pd(ri, load8(wx, is + p)), _mm512_mul_pd(rj, load8(wx, js + p)));
        const __m512d sy = _mm512_add_pd(_mm512_mul_pd(ri, load8(wy, is + p)), _mm512_mul_pd(rj, load8(wy, js + p)));
        const __m512d sz = _mm512_add_pd(_mm512_mul_pd(ri, load8(wz, is + p)), _mm512_mul_pd(rj, load8(wz, js + p)));
        const __m512d cvx = _mm512_sub_pd(_mm512_sub_pd(load8(vx, js + p), load8(vx, is + p)),
                                          _mm512_sub_pd(_mm512_mul_pd(sy, nz), _mm512_mul_pd(sz, ny)));
        const __m512d cvy = _mm512_sub_pd(_mm512_sub_pd(load8(vy, js + p), load8(vy, is + p)),
                                          _mm512_sub_pd(_mm512_mul_pd(sz, nx), _mm512_mul_pd(sx, nz)));
        const __m512d cvz = _mm512_sub_pd(_mm512_sub_pd(load8(vz, js + p), load8(vz, is + p)),
                                          _mm512_sub_pd(_mm512_mul_pd(sx, ny), _mm512_mul_pd(sy, nx)));
        __m512d reduced_mass = zero;
        if (viscous) {
            const __m512d mi = load8(mass, is + p), mj = load8(mass, js + p);
            reduced_mass = _mm512_div_pd(_mm512_mul_pd(mi, mj), _mm512_add_pd(mi, mj));
        }
        const __m512d vn = dot8(cvx, cvy, cvz, nx, ny, nz);
        const __m512d vtx = _mm512_sub_pd(cvx, _mm512_mul_pd(vn, nx));
        const __m512d vty = _mm512_sub_pd(cvy, _mm512_mul_pd(vn, ny));
        const __m512d vtz = _mm512_sub_pd(cvz, _mm512_mul_pd(vn, nz));
        const __m512d normal =
            _mm512_sub_pd(_mm512_mul_pd(kn, overlap), _mm512_mul_pd(_mm512_mul_pd(reduced_mass, gn), vn));
        __m512d hsx = _mm512_loadu_pd(hx + p), hsy = _mm512_loadu_pd(hy + p), hsz = _mm512_loadu_pd(hz + p);
        {
            const __m512d sn = dot8(hsx, hsy, hsz, nx, ny, nz);
            const __mmask8 turned = _mm512_cmp_pd_mask(sn, zero, _CMP_NEQ_UQ);
            const __m512d before = dot8(hsx, hsy, hsz, hsx, hsy, hsz);
            const __m512d px = _mm512_sub_pd(hsx, _mm512_mul_pd(sn, nx));
            const __m512d py = _mm512_sub_pd(hsy, _mm512_mul_pd(sn, ny));
            const __m512d pz = _mm512_sub_pd(hsz, _mm512_mul_pd(sn, nz));
            const __m512d lost = _mm512_mul_pd(sn, sn);
            const __mmask8 slight = _mm512_cmp_pd_mask(lost, _mm512_mul_pd(small_turn, before), _CMP_LT_OQ);
            const __m512d keep = _mm512_add_pd(one, _mm512_div_pd(_mm512_mul_pd(half, lost), before));
            __m512d qx = _mm512_mul_pd(px, keep), qy = _mm512_mul_pd(py, keep), qz = _mm512_mul_pd(pz, keep);
            const __mmask8 exact = static_cast<__mmask8>(turned & contact & ~slight);
            if (exact != 0) {
                const __m512d after = dot8(px, py, pz, px, py, pz);
                const __m512d keep_exact = sqrt8(_mm512_div_pd(before, after));
                const __mmask8 positive = _mm512_cmp_pd_mask(after, zero, _CMP_GT_OQ);
                // slight ? q : (positive ? p * keep_exact : p)
                qx = _mm512_mask_blend_pd(slight, _mm512_mask_blend_pd(positive, px, _mm512_mul_pd(px, keep_exact)), qx);
                qy = _mm512_mask_blend_pd(slight, _mm512_mask_blend_pd(positive, py, _mm512_mul_pd(py, keep_exact)), qy);
                qz = _mm512_mask_blend_pd(slight, _mm512_mask_blend_pd(positive, pz, _mm512_mul_pd(pz, keep_exact)), qz);
            }
            hsx = _mm512_mask_blend_pd(turned, hsx, qx);
            hsy = _mm512_mask_blend_pd(turned, hsy, qy);
            hsz = _mm512_mask_blend_pd(turned, hsz, qz);
        }
        hsx = _mm512_add_pd(hsx, _mm512_mul_pd(vtx, dt));
        hsy = _mm512_add_pd(hsy, _mm512_mul_pd(vty, dt));
        hsz = _mm512_add_pd(hsz, _mm512_mul_pd(vtz, dt));
        const __m512d dashpot = _mm512_mul_pd(reduced_mass, gt);
        __m512d ftx = _mm512_add_pd(_mm512_mul_pd(ks, hsx), _mm512_mul_pd(dashpot, vtx));
        __m512d fty = _mm512_add_pd(_mm512_mul_pd(ks, hsy), _mm512_mul_pd(dashpot, vty));
        __m512d ftz = _mm512_add_pd(_mm512_mul_pd(ks, hsz), _mm512_mul_pd(dashpot, vtz));
        const __m512d limit = _mm512_mul_pd(mu, _mm512_abs_pd(normal));
        const __m512d ft2 = dot8(ftx, fty, ftz, ftx, fty, ftz);
        const __mmask8 sliding = _mm512_cmp_pd_mask(ft2, _mm512_mul_pd(limit, limit), _CMP_GT_OQ);
        if ((sliding & contact) != 0) {
            const __m512d scale = _mm512_div_pd(limit, sqrt8(ft2));
            const __m512d cx = _mm512_mul_pd(ftx, scale), cy = _mm512_mul_pd(fty, scale),
                          cz = _mm512_mul_pd(ftz, scale);
            hsx = _mm512_mask_blend_pd(sliding, hsx, _mm512_div_pd(_mm512_sub_pd(cx, _mm512_mul_pd(dashpot, vtx)), ks));
            hsy = _mm512_mask_blend_pd(sliding, hsy, _mm512_div_pd(_mm512_sub_pd(cy, _mm512_mul_pd(dashpot, vty)), ks));
            hsz = _mm512_mask_blend_pd(sliding, hsz, _mm512_div_pd(_mm512_sub_pd(cz, _mm512_mul_pd(dashpot, vtz)), ks));
            ftx = _mm512_mask_blend_pd(sliding, ftx, cx);
            fty = _mm512_mask_blend_pd(sliding, fty, cy);
            ftz = _mm512_mask_blend_pd(sliding, ftz, cz);
        }
        _mm512_storeu_pd(hx + p, _mm512_maskz_mov_pd(contact, hsx));
        _mm512_storeu_pd(hy + p, _mm512_maskz_mov_pd(contact, hsy));
        _mm512_storeu_pd(hz + p, _mm512_maskz_mov_pd(contact, hsz));
        const __m512d minus_normal = negate8(normal);
        const __m512d row[8] = {
            _mm512_maskz_mov_pd(contact, _mm512_add_pd(_mm512_mul_pd(minus_normal, nx), ftx)),
            _mm512_maskz_mov_pd(contact, _mm512_add_pd(_mm512_mul_pd(minus_normal, ny), fty)),
            _mm512_maskz_mov_pd(contact, _mm512_add_pd(_mm512_mul_pd(minus_normal, nz), ftz)),
            _mm512_maskz_mov_pd(contact, _mm512_sub_pd(_mm512_mul_pd(ny, ftz), _mm512_mul_pd(nz, fty))),
            _mm512_maskz_mov_pd(contact, _mm512_sub_pd(_mm512_mul_pd(nz, ftx), _mm512_mul_pd(nx, ftz))),
            _mm512_maskz_mov_pd(contact, _mm512_sub_pd(_mm512_mul_pd(nx, fty), _mm512_mul_pd(ny, ftx))),
            _mm512_maskz_mov_pd(contact, normal),
            zero};
                // the flag word: 1 where in contact
        const __m256d flags_low = _mm256_maskz_mov_pd(static_cast<__mmask8>(contact & 0xF), flag_bits);
        const __m256d flags_high = _mm256_maskz_mov_pd(static_cast<__mmask8>(contact >> 4), flag_bits);
        __m256d first[4], second[4];
        transpose4(lower4(row[0]), lower4(row[1]), lower4(row[2]),
                   lower4(row[3]), first);
        transpose4(lower4(row[4]), lower4(row[5]), lower4(row[6]),
                   flags_low, second);
        for (int l = 0; l < 4; ++l) {
            _mm256_storeu_pd(reinterpret_cast<double*>(out + l), first[l]);
            _mm256_storeu_pd(reinterpret_cast<double*>(out + l) + 4, second[l]);
        }
        transpose4(upper4(row[0]), upper4(row[1]),
                   upper4(row[2]), upper4(row[3]), first);
        transpose4(upper4(row[4]), upper4(row[5]),
                   upper4(row[6]), flags_high, second);
        for (int l = 0; l < 4; ++l) {
            _mm256_storeu_pd(reinterpret_cast<double*>(out + 4 + l), first[l]);
            _mm256_storeu_pd(reinterpret_cast<double*>(out + 4 + l) + 4, second[l]);
        }
    }
    bool too_deep = deep != 0;
    for (; p < end; ++p)
        if (pair(p)) too_deep = true;
    return too_deep;
}
#undef CRUSHPROB_DEM_AVX512_FN
#endif

// The per-particle arrays of a step as raw pointers (see pair_kernel).
// Valid until the next rebuild.
struct simulation::particle_kernel {
    double* __restrict x;
    double* __restrict y;
    double* __restrict z;
    double* __restrict vx;
    double* __restrict vy;
    double* __restrict vz;
    double* __restrict wx;
    double* __restrict wy;
    double* __restrict wz;
    double* __restrict ax;
    double* __restrict ay;
    double* __restrict az;
    double* __restrict alx;
    double* __restrict aly;
    double* __restrict alz;
    double* __restrict max_normal;
    const double* __restrict x0;
    const double* __restrict y0;
    const double* __restrict z0;
    const double* __restrict inv_mass;
    const double* __restrict inv_inertia;
    const double* __restrict rad;
    double dt, half, alpha;
    vector_isa isa;

    // Gathers particle i's forces, damps them and stores its accelerations.
    void accelerate(const simulation& sim, std::size_t i) const {
        double f[3], t[3];
        sim.gather(i, f, t, max_normal[i]);
        if (alpha > 0) {
            const double v[3] = {vx[i], vy[i], vz[i]};
            const double w[3] = {wx[i], wy[i], wz[i]};
            for (int a = 0; a < 3; ++a) {
                f[a] -= damping_term(alpha, f[a], v[a]);
                t[a] -= damping_term(alpha, t[a], w[a]);
            }
        }
        ax[i] = f[0] * inv_mass[i], ay[i] = f[1] * inv_mass[i], az[i] = f[2] * inv_mass[i];
        alx[i] = t[0] * inv_inertia[i], aly[i] = t[1] * inv_inertia[i];
        alz[i] = t[2] * inv_inertia[i];
    }
    // Half a kick with the stored accelerations; false if a velocity
    // component is not finite.
    bool kick(std::size_t i) const {
        vx[i] += half * ax[i], vy[i] += half * ay[i], vz[i] += half * az[i];
        wx[i] += half * alx[i], wy[i] += half * aly[i], wz[i] += half * alz[i];
        return std::isfinite(vx[i] + vy[i] + vz[i] + wx[i] + wy[i] + wz[i]) ||
               (std::isfinite(vx[i]) && std::isfinite(vy[i]) && std::isfinite(vz[i]) && std::isfinite(wx[i]) &&
                std::isfinite(wy[i]) && std::isfinite(wz[i]));
    }
    // The drift; returns the squared displacement since the last build.
    double drift(std::size_t i) const {
        x[i] += dt * vx[i], y[i] += dt * vy[i], z[i] += dt * vz[i];
        const double dx = x[i] - x0[i], dy = y[i] - y0[i], dz = z[i] - z0[i];
        return dx * dx + dy * dy + dz * dz;
    }
    // The fused loop of run_without_crushing for particle i: forces and the
    // second half-kick of this step, then (unless `last`) the first half-kick
    // and drift of the next, raising max_d2 to the squared displacement.
    // False if a value is not finite (the particle is then left as step()
    // leaves it, for the diagnosis).
    [[gnu::always_inline]] bool advance(const simulation& sim, std::size_t i, bool last, double& max_d2) const {
        accelerate(sim, i);
        if (!kick(i)) return false;
        if (last) return true;
        kick(i);
        const double d2 = drift(i);
        if (!(d2 <= max_d2)) max_d2 = d2;  // also catches NaN
        return std::isfinite(d2);
    }
#if CRUSHPROB_DEM_AVX2
    CRUSHPROB_DEM_VECTOR_BODY bool advance_vector(const simulation& sim, std::size_t begin, std::size_t end,
                                                  bool last, double& max_d2) const;
    CRUSHPROB_DEM_TARGET_AVX2 bool advance_avx2(const simulation& sim, std::size_t begin, std::size_t end, bool last,
                                                double& max_d2) const;
    CRUSHPROB_DEM_TARGET_AVX512 bool advance_avx512(const simulation& sim, std::size_t begin, std::size_t end,
                                                    bool last, double& max_d2) const;
#endif
    // advance() for particles [begin, end); false if a value is not finite.
    bool advance(const simulation& sim, std::size_t begin, std::size_t end, bool last, double& max_d2) const {
#if CRUSHPROB_DEM_AVX2
        if (isa == vector_isa::avx512) return advance_avx512(sim, begin, end, last, max_d2);
        if (isa == vector_isa::avx2) return advance_avx2(sim, begin, end, last, max_d2);
#endif
        bool finite = true;
        for (std::size_t i = begin; i < end; ++i)
            if (!advance(sim, i, last, max_d2)) finite = false;
        return finite;
    }
};

#if CRUSHPROB_DEM_AVX2
// advance() four particles at a time, the same operations in the same order
// lane by lane: each particle's pair slots are summed as two vectors (the
// slot's first four doubles fx, fy, fz, cx and its last four cy, cz, normal,
// flag, the normal by max), its wall forces added in scalar code, then four
// particles are transposed into vectors for the damping, the kicks and the
// drift.
CRUSHPROB_DEM_VECTOR_BODY bool simulation::particle_kernel::advance_vector(const simulation& sim, std::size_t begin,
                                                                           std::size_t end, bool last,
                                                                           double& max_d2) const {
    const pair_result* __restrict result = sim.result_.data();
    const std::uint32_t* __restrict gather_first = sim.gather_first_.data();
    const std::uint32_t* __restrict gather_slots = sim.gather_slots_.data();
    const double* __restrict mass = sim.mass_.data();
    // The members as local restrict pointers: the stores below could
    // otherwise alias *this, and every pointer would be reloaded.
    double* __restrict x = this->x;
    double* __restrict y = this->y;
    double* __restrict z = this->z;
    double* __restrict vx = this->vx;
    double* __restrict vy = this->vy;
    double* __restrict vz = this->vz;
    double* __restrict wx = this->wx;
    double* __restrict wy = this->wy;
    double* __restrict wz = this->wz;
    double* __restrict ax = this->ax;
    double* __restrict ay = this->ay;
    double* __restrict az = this->az;
    double* __restrict alx = this->alx;
    double* __restrict aly = this->aly;
    double* __restrict alz = this->alz;
    double* __restrict max_normal = this->max_normal;
    const double* __restrict x0 = this->x0;
    const double* __restrict y0 = this->y0;
    const double* __restrict z0 = this->z0;
    const double* __restrict inv_mass = this->inv_mass;
    const double* __restrict inv_inertia = this->inv_inertia;
    const double* __restrict rad = this->rad;
    const double alpha = this->alpha;
    const bool viscous_walls = sim.k_.viscous_normal_rate != 0;
    const __m256d wall_k = _mm256_set1_pd(sim.k_.wall_normal), wall_rate = _mm256_set1_pd(sim.k_.viscous_normal_rate);
    double wall_position[6], wall_velocity[6];
    for (int w = 0; w < 6; ++w) wall_position[w] = sim.walls_.position[w], wall_velocity[w] = sim.walls_.velocity[w];
    const __m256d zero = _mm256_setzero_pd(), sign_bit = _mm256_set1_pd(-0.0);
    const __m256d infinity = _mm256_set1_pd(std::numeric_limits<double>::infinity());
    // fx, fy, fz are subtracted for the second member, cx is added
    const __m256d second_sign = _mm256_set_pd(0.0, -0.0, -0.0, -0.0);
    const __m256d flips[2] = {zero, second_sign};  // by the slot's second-member bit
    const __m256d alpha4 = _mm256_set1_pd(alpha), half4 = _mm256_set1_pd(half), dt4 = _mm256_set1_pd(dt);
    bool finite = true;
    __m256d max4 = zero;
    std::size_t i0 = begin;
    for (; i0 + 4 <= end; i0 += 4) {
        const __m256d radius = _mm256_loadu_pd(rad + i0);
        alignas(32) double sums[4][8];
        for (std::size_t l = 0; l < 4; ++l) {
            const std::size_t i = i0 + l;
            __m256d a = zero, b = zero;
            for (std::uint32_t e = gather_first[i], stop = gather_first[i + 1]; e < stop; ++e) {
                const std::uint32_t slot = gather_slots[e];
                const double* r = reinterpret_cast<const double*>(result + (slot & ~second_member_bit));
                // a + r as the first member, a + (-r) (= a - r) for fx, fy, fz as the second
                const __m256d flip = flips[slot >> 31];
                const __m256d rb = _mm256_loadu_pd(r + 4);
                a = _mm256_add_pd(a, _mm256_xor_pd(_mm256_loadu_pd(r), flip));
                // cy, cz added; normal (and the flag word) by max, as std::max(b, r)
                b = _mm256_blend_pd(_mm256_add_pd(b, rb), _mm256_max_pd(rb, b), 0xC);
            }
            _mm256_store_pd(sums[l], a);
            _mm256_store_pd(sums[l] + 4, b);
        }
        __m256d f[4], c[4];
        transpose4(_mm256_load_pd(sums[0]), _mm256_load_pd(sums[1]), _mm256_load_pd(sums[2]),
                   _mm256_load_pd(sums[3]), f);
        transpose4(_mm256_load_pd(sums[0] + 4), _mm256_load_pd(sums[1] + 4), _mm256_load_pd(sums[2] + 4),
                   _mm256_load_pd(sums[3] + 4), c);
        // f = fx, fy, fz, cx; c = cy, cz, max normal, flags
        __m256d force[3] = {f[0], f[1], f[2]};
        __m256d fmax = c[2];
        __m256d torque[3] = {_mm256_mul_pd(radius, f[3]), _mm256_mul_pd(radius, c[0]), _mm256_mul_pd(radius, c[1])};
        double* const v_of[3] = {vx + i0, vy + i0, vz + i0};
        double* const w_of[3] = {wx + i0, wy + i0, wz + i0};
        __m256d v[3], w[3];
        for (int d = 0; d < 3; ++d) v[d] = _mm256_loadu_pd(v_of[d]), w[d] = _mm256_loadu_pd(w_of[d]);
        // add_wall_forces() and wall_normal_force(), wall by wall in the same
        // order, each where the lane's sphere reaches the wall
        {
            const double* const centre_of[3] = {x + i0, y + i0, z + i0};
            const __m256d damper = viscous_walls ? _mm256_mul_pd(_mm256_loadu_pd(mass + i0), wall_rate) : zero;
            for (int d = 0; d < 3; ++d) {
                const __m256d centre = _mm256_loadu_pd(centre_of[d]);
                const __m256d low_gap = _mm256_sub_pd(centre, _mm256_set1_pd(wall_position[2 * d]));
                const __m256d low = _mm256_cmp_pd(low_gap, radius, _CMP_LT_OQ);
                if (_mm256_movemask_pd(low) != 0) {
                    const __m256d approach = _mm256_sub_pd(_mm256_set1_pd(wall_velocity[2 * d]), v[d]);
                    const __m256d fn = _mm256_add_pd(_mm256_mul_pd(wall_k, _mm256_sub_pd(radius, low_gap)),
                                                     _mm256_mul_pd(damper, approach));
                    force[d] = select4(low, _mm256_add_pd(force[d], fn), force[d]);
                    fmax = select4(low, _mm256_max_pd(fn, fmax), fmax);
                }
                const __m256d high_gap = _mm256_sub_pd(_mm256_set1_pd(wall_position[2 * d + 1]), centre);
                const __m256d high = _mm256_cmp_pd(high_gap, radius, _CMP_LT_OQ);
                if (_mm256_movemask_pd(high) != 0) {
                    const __m256d approach = _mm256_sub_pd(v[d], _mm256_set1_pd(wall_velocity[2 * d + 1]));
                    const __m256d fn = _mm256_add_pd(_mm256_mul_pd(wall_k, _mm256_sub_pd(radius, high_gap)),
                                                     _mm256_mul_pd(damper, approach));
                    force[d] = select4(high, _mm256_sub_pd(force[d], fn), force[d]);
                    fmax = select4(high, _mm256_max_pd(fn, fmax), fmax);
                }
            }
        }
        _mm256_storeu_pd(max_normal + i0, fmax);
        if (alpha > 0) {
            // damping_term(): copysign(alpha |F|, v), 0 where v == 0
            for (int d = 0; d < 3; ++d) {
                const __m256d fterm = _mm256_or_pd(
                    _mm256_andnot_pd(sign_bit, _mm256_mul_pd(alpha4, _mm256_andnot_pd(sign_bit, force[d]))),
                    _mm256_and_pd(sign_bit, v[d]));
                force[d] = _mm256_sub_pd(force[d], _mm256_and_pd(_mm256_cmp_pd(v[d], zero, _CMP_NEQ_UQ), fterm));
                const __m256d tterm = _mm256_or_pd(
                    _mm256_andnot_pd(sign_bit, _mm256_mul_pd(alpha4, _mm256_andnot_pd(sign_bit, torque[d]))),
                    _mm256_and_pd(sign_bit, w[d]));
                torque[d] = _mm256_sub_pd(torque[d], _mm256_and_pd(_mm256_cmp_pd(w[d], zero, _CMP_NEQ_UQ), tterm));
            }
        }
        const __m256d im = _mm256_loadu_pd(inv_mass + i0), ii = _mm256_loadu_pd(inv_inertia + i0);
        double* const a_of[3] = {ax + i0, ay + i0, az + i0};
        double* const al_of[3] = {alx + i0, aly + i0, alz + i0};
        __m256d acc[3], alpha_acc[3];
        for (int d = 0; d < 3; ++d) {
            acc[d] = _mm256_mul_pd(force[d], im);
            alpha_acc[d] = _mm256_mul_pd(torque[d], ii);
            _mm256_storeu_pd(a_of[d], acc[d]);
            _mm256_storeu_pd(al_of[d], alpha_acc[d]);
        }
        for (int d = 0; d < 3; ++d) {
            v[d] = _mm256_add_pd(v[d], _mm256_mul_pd(half4, acc[d]));
            w[d] = _mm256_add_pd(w[d], _mm256_mul_pd(half4, alpha_acc[d]));
            _mm256_storeu_pd(v_of[d], v[d]);
            _mm256_storeu_pd(w_of[d], w[d]);
        }
        // A finite sum means six finite components; otherwise kick()'s own
        // test, lane by lane, and the scalar code for the finite lanes.
        const __m256d sum = _mm256_add_pd(
            _mm256_add_pd(_mm256_add_pd(_mm256_add_pd(_mm256_add_pd(v[0], v[1]), v[2]), w[0]), w[1]), w[2]);
        if (_mm256_movemask_pd(_mm256_cmp_pd(_mm256_andnot_pd(sign_bit, sum), infinity, _CMP_LT_OQ)) != 0xF) {
            for (std::size_t i = i0; i < i0 + 4; ++i) {
                if (!(std::isfinite(vx[i]) && std::isfinite(vy[i]) && std::isfinite(vz[i]) && std::isfinite(wx[i]) &&
                      std::isfinite(wy[i]) && std::isfinite(wz[i]))) {
                    finite = false;
                    continue;
                }
                if (last) continue;
                kick(i);
                const double d2 = drift(i);
                if (!(d2 <= max_d2)) max_d2 = d2;
                finite = finite && std::isfinite(d2);
            }
            continue;
        }
        if (last) continue;
        double* const x_of[3] = {x + i0, y + i0, z + i0};
        const double* const x0_of[3] = {x0 + i0, y0 + i0, z0 + i0};
        __m256d disp[3];
        for (int d = 0; d < 3; ++d) {
            v[d] = _mm256_add_pd(v[d], _mm256_mul_pd(half4, acc[d]));
            w[d] = _mm256_add_pd(w[d], _mm256_mul_pd(half4, alpha_acc[d]));
            _mm256_storeu_pd(v_of[d], v[d]);
            _mm256_storeu_pd(w_of[d], w[d]);
            const __m256d moved = _mm256_add_pd(_mm256_loadu_pd(x_of[d]), _mm256_mul_pd(dt4, v[d]));
            _mm256_storeu_pd(x_of[d], moved);
            disp[d] = _mm256_sub_pd(moved, _mm256_loadu_pd(x0_of[d]));
        }
        const __m256d d2 = dot4(disp[0], disp[1], disp[2], disp[0], disp[1], disp[2]);
        if (_mm256_movemask_pd(_mm256_cmp_pd(d2, infinity, _CMP_LT_OQ)) != 0xF) finite = false;
        max4 = _mm256_blendv_pd(d2, max4, _mm256_cmp_pd(d2, max4, _CMP_LE_OQ));
    }
    alignas(32) double lanes[4];
    _mm256_store_pd(lanes, max4);
    for (const double m : lanes)
        if (!(m <= max_d2)) max_d2 = m;
    for (; i0 < end; ++i0)
        if (!advance(sim, i0, last, max_d2)) finite = false;
    return finite;
}

CRUSHPROB_DEM_TARGET_AVX2 bool simulation::particle_kernel::advance_avx2(const simulation& sim, std::size_t begin,
                                                                         std::size_t end, bool last,
                                                                         double& max_d2) const {
    return advance_vector(sim, begin, end, last, max_d2);
}
CRUSHPROB_DEM_TARGET_AVX512 bool simulation::particle_kernel::advance_avx512(const simulation& sim,
                                                                             std::size_t begin, std::size_t end,
                                                                             bool last, double& max_d2) const {
    return advance_vector(sim, begin, end, last, max_d2);
}
#endif

simulation::particle_kernel simulation::particle_kernel_now() {
    return {x_.data(),   y_.data(),   z_.data(),   vx_.data(),  vy_.data(),  vz_.data(),
            wx_.data(),  wy_.data(),  wz_.data(),  ax_.data(),  ay_.data(),  az_.data(),
            alx_.data(), aly_.data(), alz_.data(), max_normal_force_.data(), x0_.data(),
            y0_.data(),  z0_.data(),  inv_mass_.data(), inv_inertia_.data(), radius_.data(), dt_, 0.5 * dt_,
            law_.damping == damping_mode::local ? law_.local_damping : 0.0, isa_};
}

simulation::pair_kernel simulation::pair_kernel_now(double shear_dt) {
    return {x_.data(),        y_.data(),        z_.data(),        vx_.data(),     vy_.data(),
            vz_.data(),       wx_.data(),       wy_.data(),       wz_.data(),     radius_.data(),
            mass_.data(),     pair_i_.data(),   pair_j_.data(),   shear_x_.data(), shear_y_.data(),
            shear_z_.data(),  result_.data(),   k_,               law_.damping == damping_mode::viscous,
            isa_,             shear_dt};
}

void simulation::compute_forces(double shear_dt) {
    int too_deep = 0;
    const long long count = static_cast<long long>(size());
    const pair_kernel pairs = pair_kernel_now(shear_dt);
    const particle_kernel particles = particle_kernel_now();
    const std::size_t pair_count = pair_j_.size();
#pragma omp parallel num_threads(settings_.threads) reduction(max : too_deep)
    {
        const auto range = split_range(pair_count, thread_number(), team_size());
        if (pairs.pairs(range.first, range.second)) too_deep = 1;
#pragma omp barrier
#pragma omp for schedule(static)
        for (long long ii = 0; ii < count; ++ii) particles.accelerate(*this, static_cast<std::size_t>(ii));
    }
    if (too_deep) throw_too_deep();
}

void simulation::throw_too_deep() const {
    const std::size_t n = size();
    double worst = 0;
    std::size_t wi = 0, wj = 0;
    for (std::size_t i = 0; i < n; ++i)
        for (std::uint32_t p = pair_first_[i]; p < pair_first_[i + 1]; ++p) {
            const std::uint32_t j = pair_j_[p];
            const double d = std::sqrt((x_[j] - x_[i]) * (x_[j] - x_[i]) + (y_[j] - y_[i]) * (y_[j] - y_[i]) +
                                       (z_[j] - z_[i]) * (z_[j] - z_[i]));
            const double ratio = (radius_[i] + radius_[j] - d) / std::min(radius_[i], radius_[j]);
            if (ratio > worst) worst = ratio, wi = i, wj = j;
        }
    std::ostringstream msg;
    msg << "crushprob-dem: run diverged at step " << steps_ << ": overlap of particles " << id_[wi] << " and "
        << id_[wj] << " is " << worst << " of the smaller radius (limit " << diverged_overlap_ratio
        << "); timestep " << dt_ << " s against the stability limit " << timestep_limit()
        << " s: reduce the timestep or the loading rate";
    throw simulation_diverged(msg.str());
}

void simulation::check_finite_or_throw() const {
    const std::size_t n = size();
    for (std::size_t i = 0; i < n; ++i) {
        const double values[] = {x_[i], y_[i], z_[i], vx_[i], vy_[i], vz_[i], wx_[i], wy_[i], wz_[i],
                                 ax_[i], ay_[i], az_[i], alx_[i], aly_[i], alz_[i]};
        for (double v : values)
            if (!std::isfinite(v)) {
                std::ostringstream msg;
                msg << "crushprob-dem: run diverged at step " << steps_ << ": particle " << id_[i]
                    << " has a non-finite position, velocity or acceleration (position " << x_[i] << ", "
                    << y_[i] << ", " << z_[i] << "; velocity " << vx_[i] << ", " << vy_[i] << ", " << vz_[i]
                    << "); timestep " << dt_ << " s against the stability limit " << timestep_limit()
                    << " s";
                throw simulation_diverged(msg.str());
            }
    }
}

// ---------------------------------------------------------------------------
// time stepping

void simulation::step() {
    if (!crushing_enabled_) {
        run_without_crushing(1);
        return;
    }
    double max_d2 = 0;
    const long long count = static_cast<long long>(size());
    int non_finite = 0;
    {
        const particle_kernel particles = particle_kernel_now();
#pragma omp parallel for num_threads(settings_.threads) schedule(static) reduction(max : max_d2, non_finite)
        for (long long ii = 0; ii < count; ++ii) {
            const auto i = static_cast<std::size_t>(ii);
            particles.kick(i);
            const double d2 = particles.drift(i);
            if (!(d2 <= max_d2)) max_d2 = d2;  // also catches NaN
            if (!std::isfinite(d2)) non_finite = 1;
        }
    }
    if (non_finite) check_finite_or_throw();
    for (int w = 0; w < 6; ++w) walls_.position[w] += dt_ * walls_.velocity[w];
    ++steps_;

    if (needs_rebuild(max_d2)) build_neighbour_list();
    compute_forces(dt_);
    handle_crushing();

    // Crushing may have removed particles and reallocated the arrays.
    const long long remaining = static_cast<long long>(size());
    const particle_kernel particles = particle_kernel_now();
#pragma omp parallel for num_threads(settings_.threads) schedule(static) reduction(max : non_finite)
    for (long long ii = 0; ii < remaining; ++ii)
        if (!particles.kick(static_cast<std::size_t>(ii))) non_finite = 1;
    if (non_finite) check_finite_or_throw();
}

bool simulation::needs_rebuild(double max_displacement2) const {
    const double growth = 2 * (radius_scale_ - radius_scale_at_build_) * max_reference_radius_;
    return 2 * std::sqrt(max_displacement2) + std::max(growth, 0.0) > settings_.skin;
}

void simulation::run(std::int64_t steps) {
    if (!crushing_enabled_) {
        run_without_crushing(steps);
        return;
    }
    for (std::int64_t s = 0; s < steps; ++s) step();
}

// The same arithmetic as step() in the same order, so the same bits, but
// with one parallel region for all the steps instead of three per step: on
// a shared machine every fork and barrier of a sleeping (passive) team
// costs a wake-up of tens of microseconds, against a step of ~1 ms. A step
// here has two barriers: after the drift (the neighbour-list check needs
// every displacement) and after the pair loop (the gather needs every
// pair). The gather, the second half-kick of step s and the first
// half-kick and drift of step s + 1 touch only particle i, so they form
// one loop; schedule(static) over the same count gives every thread the
// same particles in each loop of the region.
void simulation::run_without_crushing(std::int64_t steps) {
    if (steps <= 0) return;
    const int threads = settings_.threads;
    const std::int64_t end_step = steps_ + steps;
    // One cache line per thread for its largest squared displacement.
    constexpr std::size_t stride = 8;
    std::vector<double> thread_max_d2(stride * static_cast<std::size_t>(threads), 0.0);
    // Set by any thread (atomic writes), read after a barrier.
    int non_finite = 0, too_deep = 0;
    const long long count = static_cast<long long>(size());
    // The region ends where a step needs a new neighbour list: the build has
    // parallel loops of its own, then the step goes on in a new region.
    bool resume_after_rebuild = false;
    for (;;) {
        bool rebuild = false;  // written by the master thread only
#pragma omp parallel num_threads(threads)
        {
            double& my_max_d2 = thread_max_d2[stride * static_cast<std::size_t>(thread_number())];
            const particle_kernel particles = particle_kernel_now();
            const pair_kernel pairs = pair_kernel_now(dt_);
            const auto my_pairs = split_range(pair_j_.size(), thread_number(), team_size());
            const auto my_particles = split_range(size(), thread_number(), team_size());
            if (!resume_after_rebuild) {
                double max_d2 = 0;
                bool finite = true;
#pragma omp for schedule(static) nowait
                for (long long ii = 0; ii < count; ++ii) {
                    const auto i = static_cast<std::size_t>(ii);
                    particles.kick(i);  // step() does not check this half-kick either
                    const double d2 = particles.drift(i);
                    if (!(d2 <= max_d2)) max_d2 = d2;  // also catches NaN
                    finite = finite && std::isfinite(d2);
                }
                my_max_d2 = max_d2;
                if (!finite) {
#pragma omp atomic write
                    non_finite = 1;
                }
            }
            for (bool drifted = !resume_after_rebuild;;) {
                if (drifted) {
#pragma omp barrier
                    // Every thread takes the same decisions from the same shared values.
                    int stop = 0;
#pragma omp atomic read
                    stop = non_finite;
                    if (stop) break;
                    double max_d2 = 0;
                    for (int t = 0; t < threads; ++t)
                        max_d2 = std::max(max_d2, thread_max_d2[stride * static_cast<std::size_t>(t)]);
                    if (needs_rebuild(max_d2)) {
#pragma omp master
                        rebuild = true;
                        break;
                    }
                    // No barrier: the pair loop reads neither the walls nor
                    // the step count, and it ends with one.
#pragma omp master
                    {
                        for (int w = 0; w < 6; ++w) walls_.position[w] += dt_ * walls_.velocity[w];
                        ++steps_;
                    }
                }
                const bool deep = pairs.pairs(my_pairs.first, my_pairs.second);
                if (deep) {
#pragma omp atomic write
                    too_deep = 1;
                }
#pragma omp barrier
                int stop = 0;
#pragma omp atomic read
                stop = too_deep;
                if (stop) {
                    // step() computes every force before it stops.
#pragma omp for schedule(static)
                    for (long long ii = 0; ii < count; ++ii)
                        particles.accelerate(*this, static_cast<std::size_t>(ii));
                    break;
                }
                // steps_ changes only after the next barrier.
                const bool last = steps_ == end_step;
                double next_max_d2 = 0;
                const bool finite = particles.advance(*this, my_particles.first, my_particles.second, last, next_max_d2);
                my_max_d2 = next_max_d2;
                if (!finite) {
#pragma omp atomic write
                    non_finite = 1;
                }
                if (last) break;
                drifted = true;
            }
        }
        if (!rebuild) break;
        for (int w = 0; w < 6; ++w) walls_.position[w] += dt_ * walls_.velocity[w];
        ++steps_;
        build_neighbour_list();
        resume_after_rebuild = true;
    }
    if (too_deep) throw_too_deep();
    if (non_finite) {
        check_finite_or_throw();
        throw simulation_diverged("crushprob-dem: run diverged at step " + std::to_string(steps_) +
                                  ": a squared displacement overflowed");
    }
}

void simulation::handle_crushing() {
    std::vector<std::size_t> crushed;
    for (std::size_t i = 0; i < size(); ++i)
        if (max_normal_force_[i] >= strength_[i] && in_crush_zone(i)) crushed.push_back(i);
    if (crushed.empty()) return;
    const double mean_before = mean_max_force_active();
    for (std::size_t i : crushed)
        pending_events_.push_back({steps_, id_[i], radius_[i], max_normal_force_[i], strength_[i], mean_before});
    crushed_total_ += static_cast<std::int64_t>(crushed.size());
    remove_particles(crushed);
    // The neighbours lose the crushed particle's contacts within this step;
    // forces are re-evaluated without advancing the shear springs again.
    compute_forces(0.0);
}

void simulation::remove_particles(const std::vector<std::size_t>& indices) {
    if (indices.size() >= size())
        throw simulation_diverged("crushprob-dem: every particle crushed at step " + std::to_string(steps_));
    std::vector<std::uint8_t> keep(size(), 1);
    for (std::size_t i : indices) keep[i] = 0;
    // Keep the shear springs of surviving contacts: the old list and its
    // springs are re-expressed in the new indices below, and the rebuild then
    // carries the springs over by particle ids.
    std::vector<std::uint32_t> old_first = pair_first_, old_j = pair_j_;
    std::vector<std::int64_t> old_id = id_;
    for_each_particle_array([&](auto& data) { keep_only(data, keep); });
    // Re-express the old list in new indices, dropping pairs of removed particles.
    std::vector<std::uint32_t> new_index(keep.size(), 0);
    std::uint32_t next = 0;
    for (std::size_t i = 0; i < keep.size(); ++i)
        if (keep[i]) new_index[i] = next++;
    std::vector<std::uint32_t> first(size() + 1, 0), js;
    std::vector<double> hx, hy, hz;
    for (std::size_t i = 0; i < keep.size(); ++i) {
        if (!keep[i]) continue;
        for (std::uint32_t p = old_first[i]; p < old_first[i + 1]; ++p) {
            if (!keep[old_j[p]]) continue;
            js.push_back(new_index[old_j[p]]);
            hx.push_back(shear_x_[p]), hy.push_back(shear_y_[p]), hz.push_back(shear_z_[p]);
        }
        first[new_index[i] + 1] = static_cast<std::uint32_t>(js.size());
    }
    pair_first_.swap(first), pair_j_.swap(js);
    shear_x_.swap(hx), shear_y_.swap(hy), shear_z_.swap(hz);
    build_neighbour_list();
}

// ---------------------------------------------------------------------------
// read-only diagnostics

std::vector<particle_spec> simulation::particles() const {
    std::vector<particle_spec> out(size());
    for (std::size_t i = 0; i < size(); ++i)
        out[i] = {id_[i], radius_[i], x_[i], y_[i], z_[i], vx_[i], vy_[i], vz_[i], wx_[i], wy_[i], wz_[i]};
    return out;
}

double simulation::box_volume() const {
    return (walls_.position[x_max] - walls_.position[x_min]) * (walls_.position[y_max] - walls_.position[y_min]) *
           (walls_.position[z_max] - walls_.position[z_min]);
}

double simulation::wall_stress_axial() const {
    double bottom = 0, top = 0;
    for (std::size_t i = 0; i < size(); ++i) {
        bottom += wall_normal_force(i, z_min);
        top += wall_normal_force(i, z_max);
    }
    const double area =
        (walls_.position[x_max] - walls_.position[x_min]) * (walls_.position[y_max] - walls_.position[y_min]);
    return 0.5 * (bottom + top) / area;
}

std::array<double, 9> simulation::love_weber_stress() const {
    std::array<double, 9> s{};
    for (std::size_t i = 0; i < size(); ++i) {
        for (std::uint32_t p = pair_first_[i]; p < pair_first_[i + 1]; ++p) {
            const pair_result& r = result_[p];
            if (!r.in_contact) continue;
            const std::uint32_t j = pair_j_[p];
            const double l[3] = {x_[j] - x_[i], y_[j] - y_[i], z_[j] - z_[i]};
            const double f[3] = {r.fx, r.fy, r.fz};
            for (int a = 0; a < 3; ++a)
                for (int b = 0; b < 3; ++b) s[3 * a + b] -= l[a] * f[b];
        }
        const double c[3] = {x_[i], y_[i], z_[i]};
        for (int w = 0; w < 6; ++w) {
            const double fn = wall_normal_force(i, w);
            if (fn == 0.0) continue;
            const int axis = w / 2;
            const bool low = w % 2 == 0;
            // arm from centre to the contact point on the wall, force on the particle
            const double arm = walls_.position[w] - c[axis];
            const double force = low ? fn : -fn;
            s[3 * axis + axis] -= arm * force;
        }
    }
    const double v = box_volume();
    for (double& e : s) e /= v;
    return s;
}

double simulation::mean_max_force_active() const {
    double sum = 0;
    std::size_t count = 0;
    for (std::size_t i = 0; i < size(); ++i)
        if (in_crush_zone(i)) sum += max_normal_force_[i], ++count;
    return count ? sum / static_cast<double>(count) : 0.0;
}

std::size_t simulation::active_count() const {
    std::size_t count = 0;
    for (std::size_t i = 0; i < size(); ++i) count += in_crush_zone(i) ? 1 : 0;
    return count;
}

double simulation::coordination() const {
    std::size_t contacts = 0;
    for (const pair_result& r : result_) contacts += r.in_contact;
    return 2.0 * static_cast<double>(contacts) / static_cast<double>(size());
}

double simulation::unbalanced_ratio() const {
    double unbalanced = 0, normal = 0;
    std::size_t contacts = 0;
    for (std::size_t i = 0; i < size(); ++i) {
        double f[3], t[3], fmax;
        gather(i, f, t, fmax);
        unbalanced += std::sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]);
    }
    for (const pair_result& r : result_)
        if (r.in_contact) normal += std::fabs(r.normal), ++contacts;
    if (contacts == 0 || normal == 0) return 0.0;
    return (unbalanced / static_cast<double>(size())) / (normal / static_cast<double>(contacts));
}

double simulation::max_overlap_ratio() const {
    double worst = 0;
    for (std::size_t i = 0; i < size(); ++i) {
        for (std::uint32_t p = pair_first_[i]; p < pair_first_[i + 1]; ++p) {
            const std::uint32_t j = pair_j_[p];
            const double d = std::sqrt((x_[j] - x_[i]) * (x_[j] - x_[i]) + (y_[j] - y_[i]) * (y_[j] - y_[i]) +
                                       (z_[j] - z_[i]) * (z_[j] - z_[i]));
            worst = std::max(worst, (radius_[i] + radius_[j] - d) / std::min(radius_[i], radius_[j]));
        }
        const double c[3] = {x_[i], y_[i], z_[i]};
        for (int w = 0; w < 6; ++w) {
            const double gap = std::fabs(c[w / 2] - walls_.position[w]);
            worst = std::max(worst, (radius_[i] - gap) / radius_[i]);
        }
    }
    return worst;
}

double simulation::kinetic_energy() const {
    double e = 0;
    for (std::size_t i = 0; i < size(); ++i) {
        e += 0.5 * mass_[i] * (vx_[i] * vx_[i] + vy_[i] * vy_[i] + vz_[i] * vz_[i]);
        e += 0.5 / inv_inertia_[i] * (wx_[i] * wx_[i] + wy_[i] * wy_[i] + wz_[i] * wz_[i]);
    }
    return e;
}

double simulation::elastic_energy() const {
    double e = 0;
    for (std::size_t i = 0; i < size(); ++i) {
        for (std::uint32_t p = pair_first_[i]; p < pair_first_[i + 1]; ++p) {
            if (!result_[p].in_contact) continue;
            const std::uint32_t j = pair_j_[p];
            const double d = std::sqrt((x_[j] - x_[i]) * (x_[j] - x_[i]) + (y_[j] - y_[i]) * (y_[j] - y_[i]) +
                                       (z_[j] - z_[i]) * (z_[j] - z_[i]));
            const double overlap = radius_[i] + radius_[j] - d;
            const double s[3] = {shear_x_[p], shear_y_[p], shear_z_[p]};
            e += 0.5 * k_.ball_normal * overlap * overlap;
            e += 0.5 * k_.ball_shear * (s[0] * s[0] + s[1] * s[1] + s[2] * s[2]);
        }
        const double c[3] = {x_[i], y_[i], z_[i]};
        for (int w = 0; w < 6; ++w) {
            const double overlap = radius_[i] - std::fabs(c[w / 2] - walls_.position[w]);
            if (overlap > 0) e += 0.5 * k_.wall_normal * overlap * overlap;
        }
    }
    return e;
}

std::array<double, 3> simulation::momentum() const {
    std::array<double, 3> p{};
    for (std::size_t i = 0; i < size(); ++i) {
        p[0] += mass_[i] * vx_[i], p[1] += mass_[i] * vy_[i], p[2] += mass_[i] * vz_[i];
    }
    return p;
}

std::vector<contact_record> simulation::contacts() const {
    std::vector<contact_record> out;
    for (std::size_t i = 0; i < size(); ++i) {
        for (std::uint32_t p = pair_first_[i]; p < pair_first_[i + 1]; ++p) {
            const pair_result& r = result_[p];
            if (!r.in_contact) continue;
            const std::uint32_t j = pair_j_[p];
            contact_record c;
            c.i = id_[i], c.j = id_[j], c.wall = 0;
            c.branch_x = x_[j] - x_[i], c.branch_y = y_[j] - y_[i], c.branch_z = z_[j] - z_[i];
            const double d = std::sqrt(c.branch_x * c.branch_x + c.branch_y * c.branch_y + c.branch_z * c.branch_z);
            const double n[3] = {c.branch_x / d, c.branch_y / d, c.branch_z / d};
            c.overlap = radius_[i] + radius_[j] - d;
            c.normal_force = r.normal;
            const double t[3] = {r.fx + r.normal * n[0], r.fy + r.normal * n[1], r.fz + r.normal * n[2]};
            c.tangential_force = std::sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]);
            out.push_back(c);
        }
        const double centre[3] = {x_[i], y_[i], z_[i]};
        for (int w = 0; w < 6; ++w) {
            const double fn = wall_normal_force(i, w);
            const double gap = std::fabs(centre[w / 2] - walls_.position[w]);
            if (radius_[i] - gap <= 0) continue;
            contact_record c;
            c.i = id_[i], c.j = -1, c.wall = w + 1;
            c.normal_force = fn;
            c.overlap = radius_[i] - gap;
            double* b[3] = {&c.branch_x, &c.branch_y, &c.branch_z};
            *b[w / 2] = walls_.position[w] - centre[w / 2];
            out.push_back(c);
        }
    }
    return out;
}

}  // namespace crushprob::dem
