#include "dem/output.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>

namespace crushprob::dem {

namespace {

std::ofstream open_for_writing(const std::string& path) {
    std::ofstream out(path);
    if (!out) throw std::runtime_error("crushprob-dem: cannot open '" + path + "' for writing");
    out.precision(10);
    return out;
}

constexpr char state_magic[8] = {'C', 'P', 'D', 'E', 'M', 'S', '0', '1'};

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

void save_state(const simulation& sim, const std::string& path) {
    std::ofstream out(path, std::ios::binary);
    if (!out) throw std::runtime_error("crushprob-dem: cannot open '" + path + "' for writing");
    const std::vector<particle_spec> particles = sim.particles();
    const std::uint64_t count = particles.size();
    out.write(state_magic, sizeof state_magic);
    out.write(reinterpret_cast<const char*>(&count), sizeof count);
    out.write(reinterpret_cast<const char*>(sim.walls().position.data()), 6 * sizeof(double));
    out.write(reinterpret_cast<const char*>(sim.walls().velocity.data()), 6 * sizeof(double));
    out.write(reinterpret_cast<const char*>(particles.data()),
              static_cast<std::streamsize>(count * sizeof(particle_spec)));
    if (!out) throw std::runtime_error("crushprob-dem: failed writing '" + path + "'");
}

saved_state load_state(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw std::runtime_error("crushprob-dem: cannot open state file '" + path + "'");
    char magic[sizeof state_magic];
    std::uint64_t count = 0;
    in.read(magic, sizeof magic);
    in.read(reinterpret_cast<char*>(&count), sizeof count);
    if (!in || !std::equal(magic, magic + sizeof magic, state_magic) || count > (std::uint64_t{1} << 32))
        throw std::runtime_error("crushprob-dem: '" + path + "' is not a crushprob-dem state file");
    saved_state state;
    in.read(reinterpret_cast<char*>(state.walls.position.data()), 6 * sizeof(double));
    in.read(reinterpret_cast<char*>(state.walls.velocity.data()), 6 * sizeof(double));
    state.particles.resize(count);
    in.read(reinterpret_cast<char*>(state.particles.data()), static_cast<std::streamsize>(count * sizeof(particle_spec)));
    if (!in) throw std::runtime_error("crushprob-dem: state file '" + path + "' is truncated");
    return state;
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
