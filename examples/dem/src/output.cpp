#include "dem/output.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <ostream>
#include <stdexcept>
#include <type_traits>

namespace crushprob::dem {

namespace {

std::ofstream open_for_writing(const std::string& path) {
    std::ofstream out(path);
    if (!out) throw std::runtime_error("crushprob-dem: cannot open '" + path + "' for writing");
    out.precision(10);
    return out;
}

constexpr char state_magic_v1[8] = {'C', 'P', 'D', 'E', 'M', 'S', '0', '1'};
constexpr char state_magic_v2[8] = {'C', 'P', 'D', 'E', 'M', 'S', '0', '2'};

}  // namespace

double finite_or_throw(double value, const char* what) {
    if (!std::isfinite(value))
        throw simulation_diverged(std::string("crushprob-dem: refusing to write a non-finite ") + what);
    return value;
}

void write_particles_csv(const simulation& sim, const std::string& path) {
    std::ofstream out = open_for_writing(path);
    out << "id,radius_m,x_m,y_m,z_m,max_normal_force_N,active\n";
    for (std::size_t i = 0; i < sim.size(); ++i) {
        out << sim.id(i) << ',' << sim.radius(i) << ',' << finite_or_throw(sim.x(i), "x") << ','
            << finite_or_throw(sim.y(i), "y") << ',' << finite_or_throw(sim.z(i), "z") << ','
            << finite_or_throw(sim.max_normal_force(i), "max normal force") << ','
            << (sim.in_crush_zone(i) ? 1 : 0) << '\n';
    }
    if (!out) throw std::runtime_error("crushprob-dem: failed writing '" + path + "'");
}

void write_contacts_csv(const simulation& sim, const std::string& path) {
    std::ofstream out = open_for_writing(path);
    out << "i,j,normal_force_N,tangential_force_N,overlap_m,branch_x_m,branch_y_m,branch_z_m,wall\n";
    for (const contact_record& c : sim.contacts()) {
        out << c.i << ',' << c.j << ',' << finite_or_throw(c.normal_force, "normal force") << ','
            << finite_or_throw(c.tangential_force, "tangential force") << ','
            << finite_or_throw(c.overlap, "overlap") << ',' << finite_or_throw(c.branch_x, "branch") << ','
            << finite_or_throw(c.branch_y, "branch") << ',' << finite_or_throw(c.branch_z, "branch") << ','
            << c.wall << '\n';
    }
    if (!out) throw std::runtime_error("crushprob-dem: failed writing '" + path + "'");
}

namespace {

// Format 1: magic, count, walls, particle_spec[count].
// Format 2: magic, then the fields of simulation::checkpoint in declaration
// order; every array as its length (uint64) and its elements.
static_assert(std::is_trivially_copyable_v<particle_spec> && std::is_trivially_copyable_v<simulation::pair_history> &&
                  std::is_trivially_copyable_v<simulation::pair_result> && std::is_trivially_copyable_v<box_walls>,
              "state files store these as raw bytes");

template <class T>
void write_raw(std::ostream& out, const T& value) {
    out.write(reinterpret_cast<const char*>(&value), sizeof value);
}

template <class T>
void write_array(std::ostream& out, const std::vector<T>& data) {
    write_raw(out, static_cast<std::uint64_t>(data.size()));
    out.write(reinterpret_cast<const char*>(data.data()), static_cast<std::streamsize>(data.size() * sizeof(T)));
}

class state_reader {
public:
    state_reader(std::istream& in, std::string path) : in_(in), path_(std::move(path)) {}
    template <class T>
    void raw(T& value) {
        in_.read(reinterpret_cast<char*>(&value), sizeof value);
        check();
    }
    template <class T>
    void array(std::vector<T>& data) {
        std::uint64_t count = 0;
        raw(count);
        if (count > (std::uint64_t{1} << 34) / sizeof(T))
            throw std::runtime_error("crushprob-dem: state file '" + path_ + "' is corrupt (array of " +
                                     std::to_string(count) + " elements)");
        data.resize(static_cast<std::size_t>(count));
        in_.read(reinterpret_cast<char*>(data.data()), static_cast<std::streamsize>(count * sizeof(T)));
        check();
    }

private:
    void check() const {
        if (!in_) throw std::runtime_error("crushprob-dem: state file '" + path_ + "' is truncated");
    }
    std::istream& in_;
    std::string path_;
};

}  // namespace

void save_state(const simulation& sim, const std::string& path) {
    std::ofstream out(path, std::ios::binary);
    if (!out) throw std::runtime_error("crushprob-dem: cannot open '" + path + "' for writing");
    const simulation::checkpoint c = sim.save_checkpoint();
    out.write(state_magic_v2, sizeof state_magic_v2);
    write_raw(out, c.walls);
    write_raw(out, c.steps), write_raw(out, c.builds), write_raw(out, c.crushed);
    write_raw(out, c.radius_scale), write_raw(out, c.radius_scale_at_build);
    write_array(out, c.particles);
    write_array(out, c.reference_radius);
    for (const auto* v : {&c.ax, &c.ay, &c.az, &c.alx, &c.aly, &c.alz, &c.max_normal_force, &c.x0, &c.y0, &c.z0})
        write_array(out, *v);
    write_array(out, c.pair_first), write_array(out, c.pair_j);
    write_array(out, c.history), write_array(out, c.result);
    if (!out) throw std::runtime_error("crushprob-dem: failed writing '" + path + "'");
}

std::unique_ptr<simulation> load_state(const std::string& path, const contact_law& law, const run_settings& settings,
                                       std::ostream* note) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw std::runtime_error("crushprob-dem: cannot open state file '" + path + "'");
    char magic[sizeof state_magic_v1];
    in.read(magic, sizeof magic);
    state_reader read(in, path);
    if (in && std::equal(magic, magic + sizeof magic, state_magic_v1)) {
        std::uint64_t count = 0;
        box_walls walls;
        read.raw(count);
        if (count > (std::uint64_t{1} << 32))
            throw std::runtime_error("crushprob-dem: '" + path + "' is not a crushprob-dem state file");
        read.raw(walls.position), read.raw(walls.velocity);
        std::vector<particle_spec> particles(static_cast<std::size_t>(count));
        for (particle_spec& p : particles) read.raw(p);
        if (note)
            *note << "note: " << path << " is a format-1 state file (no shear springs): the run starts with fresh "
                  << "tangential springs; write it again (--prepared / --save-final) for an exact continuation\n";
        return std::make_unique<simulation>(particles, walls, law, settings);
    }
    if (!in || !std::equal(magic, magic + sizeof magic, state_magic_v2))
        throw std::runtime_error("crushprob-dem: '" + path + "' is not a crushprob-dem state file");
    simulation::checkpoint c;
    read.raw(c.walls);
    read.raw(c.steps), read.raw(c.builds), read.raw(c.crushed);
    read.raw(c.radius_scale), read.raw(c.radius_scale_at_build);
    read.array(c.particles);
    read.array(c.reference_radius);
    for (auto* v : {&c.ax, &c.ay, &c.az, &c.alx, &c.aly, &c.alz, &c.max_normal_force, &c.x0, &c.y0, &c.z0})
        read.array(*v);
    read.array(c.pair_first), read.array(c.pair_j);
    read.array(c.history), read.array(c.result);
    return std::make_unique<simulation>(c, law, settings);
}

void write_lammps_data(const simulation& sim, const std::string& path) {
    std::ofstream out = open_for_writing(path);
    out.precision(17);
    const box_walls& w = sim.walls();
    // The simulation box is padded: the walls are fixes in the deck, and a
    // sphere pressed into a wall must not count as leaving the box.
    const double pad = 0.005;
    out << "crushprob-dem prepared sample (atom_style sphere, units si); walls at "
        << w.position[x_min] << ' ' << w.position[x_max] << ' ' << w.position[y_min] << ' ' << w.position[y_max]
        << ' ' << w.position[z_min] << ' ' << w.position[z_max] << "\n\n"
        << sim.size() << " atoms\n1 atom types\n\n"
        << w.position[x_min] - pad << ' ' << w.position[x_max] + pad << " xlo xhi\n"
        << w.position[y_min] - pad << ' ' << w.position[y_max] + pad << " ylo yhi\n"
        << w.position[z_min] - pad << ' ' << w.position[z_max] + pad << " zlo zhi\n\nAtoms # sphere\n\n";
    for (std::size_t i = 0; i < sim.size(); ++i)
        out << sim.id(i) + 1 << " 1 " << 2 * sim.radius(i) << ' ' << sim.law().density << ' ' << sim.x(i) << ' '
            << sim.y(i) << ' ' << sim.z(i) << '\n';
}

}  // namespace crushprob::dem
