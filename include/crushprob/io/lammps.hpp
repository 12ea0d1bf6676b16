#ifndef CRUSHPROB_IO_LAMMPS_HPP
#define CRUSHPROB_IO_LAMMPS_HPP

/// \file
/// Streaming readers of LAMMPS text dumps: `dump local` of
/// `compute pair/local` joined with `compute property/local patom1 patom2`,
/// and `dump custom` atom files (radii, positions, and the per-atom wall
/// contacts of `fix wall/gran ... contacts`). Every file may hold many
/// snapshots; next_snapshot() moves from one to the next.
///
/// What the columns mean for the granular pair styles (LAMMPS 29 Sep 2021 /
/// Debian's 2022 package, checked against pair_gran_hooke_history.cpp):
/// `single()` returns the normal force divided by the distance in `fforce`,
/// so `compute pair/local force` is the signed normal force [N] (positive
/// when repulsive, viscous damping included) and `fx fy fz` are its
/// components along the line of centres (the force on the first atom); the
/// tangential force goes to the pair style's extra values, `p1 p2 p3` its
/// components and `p4` its magnitude for gran/hooke/history. The robust
/// choice is therefore `force` for the normal force; `fx fy fz` work too
/// (their norm is the same magnitude, its sign lost). Pairs closer than the
/// neighbour cutoff but not touching are listed with zero force; they are
/// not contacts and the reader drops them (counted, see dropped_entries()).

#include <crushprob/core/error.hpp>
#include <crushprob/io/csv.hpp>
#include <crushprob/io/detail/dump_snapshot.hpp>
#include <crushprob/io/detail/fields.hpp>
#include <crushprob/io/records.hpp>
#include <crushprob/io/reduce.hpp>

#include <array>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace crushprob {
namespace io {

/// Column names of a LAMMPS `dump local` of contacts. The defaults match
/// examples/lammps/in.compress:
///
///     compute pair all pair/local force p1 p2 p3
///     compute ids all property/local patom1 patom2
///     dump contacts all local N contacts.dump index c_ids[1] c_ids[2] c_pair[1] c_pair[2] c_pair[3] c_pair[4]
///
/// An empty name means the dump does not carry that quantity.
struct lammps_local_columns {
    std::string id1 = "c_ids[1]";              ///< patom1: id of the first atom
    std::string id2 = "c_ids[2]";              ///< patom2: id of the second atom
    std::string normal_force = "c_pair[1]";    ///< pair/local `force` [N]; empty: use force_vector
    std::array<std::string, 3> force_vector{};  ///< pair/local `fx fy fz` [N], used when normal_force is empty
    /// the tangential force components [N] (`p1 p2 p3` of gran/hooke/history); empty names: none
    std::array<std::string, 3> tangential_vector{"c_pair[2]", "c_pair[3]", "c_pair[4]"};
    /// keep entries whose normal force is exactly zero (pairs inside the
    /// neighbour cutoff that do not touch); off by default
    bool keep_zero_force_entries = false;
};

/// Reads contacts from a LAMMPS `dump local` file, snapshot by snapshot.
class lammps_local_reader {
public:
    /// Opens `path`; the columns are resolved at each snapshot header. Throws
    /// invalid_parameter when `columns` names neither a normal force nor a
    /// force vector.
    explicit lammps_local_reader(std::string path, lammps_local_columns columns = {})
        : dump_(std::move(path), "ENTRIES"), names_(std::move(columns)) {
        if (names_.normal_force.empty() && names_.force_vector[0].empty())
            throw invalid_parameter("crushprob: lammps_local_reader: parameter 'columns' must name "
                                    "a normal force or a force vector, got neither");
    }

    /// Moves to the next snapshot; false at the end of the file.
    bool next_snapshot() {
        if (!dump_.next_snapshot()) return false;
        id1_ = dump_.require_column(names_.id1);
        id2_ = dump_.require_column(names_.id2);
        if (!names_.normal_force.empty()) {
            normal_ = dump_.require_column(names_.normal_force);
        } else {
            normal_.reset();
            for (int a = 0; a < 3; ++a) force_[a] = dump_.require_column(names_.force_vector[a]);
        }
        has_tangential_ = !names_.tangential_vector[0].empty();
        if (has_tangential_)
            for (int a = 0; a < 3; ++a)
                tangential_[a] = dump_.require_column(names_.tangential_vector[a]);
        dropped_ = 0;
        return true;
    }

    /// The next contact of the current snapshot; false at its end.
    bool next(contact_record& out) {
        std::string_view line;
        const auto& src = dump_.source();
        while (dump_.next_data_line(line)) {
            const auto& f = dump_.fields();
            // Ids first, so that a dropped entry is still checked.
            out.i = detail::parse_id(src, f[id1_], names_.id1);
            out.j = detail::parse_id(src, f[id2_], names_.id2);
            if (normal_) {
                out.normal_force = detail::parse_double(src, f[*normal_], names_.normal_force);
            } else {
                vector3 force{};
                for (int a = 0; a < 3; ++a)
                    force[a] = detail::parse_double(src, f[force_[a]], names_.force_vector[a]);
                out.normal_force = detail::norm(force);
            }
            if (out.normal_force == 0 && !names_.keep_zero_force_entries) {
                ++dropped_;
                continue;
            }
            out.wall = false;
            out.branch.reset();
            out.overlap.reset();
            out.tangential_force.reset();
            out.tangential_on_i.reset();
            if (has_tangential_) {
                vector3 t{};
                for (int a = 0; a < 3; ++a)
                    t[a] = detail::parse_double(src, f[tangential_[a]], names_.tangential_vector[a]);
                out.tangential_force = detail::norm(t);
                // gran styles add p1..p3 to the force on the first atom
                out.tangential_on_i = t;
            }
            return true;
        }
        return false;
    }

    /// Throws parse_error at the column of `which` in the line last read.
    [[noreturn]] void fail_at(contact_field which, const std::string& what) const {
        const std::size_t k = which == contact_field::j ? id2_
                              : which == contact_field::i ? id1_
                                                          : normal_.value_or(force_[0]);
        dump_.source().fail(dump_.fields()[k].column, what);
    }

    /// Timestep of the current snapshot.
    std::int64_t timestep() const noexcept { return dump_.timestep(); }
    /// Box of the current snapshot [m].
    const box_bounds& box() const noexcept { return dump_.box(); }
    /// Number of entries the current snapshot announced.
    std::int64_t announced_entries() const noexcept { return dump_.announced(); }
    /// Entries of the current snapshot dropped so far for zero force.
    std::int64_t dropped_entries() const noexcept { return dropped_; }
    /// The path being read.
    const std::string& path() const noexcept { return dump_.source().path(); }

private:
    detail::dump_snapshot_reader dump_;
    lammps_local_columns names_;
    std::size_t id1_ = 0, id2_ = 0;
    std::optional<std::size_t> normal_;
    std::array<std::size_t, 3> force_{}, tangential_{};
    bool has_tangential_ = false;
    std::int64_t dropped_ = 0;
};

/// The per-atom array of one `fix wall/gran ... contacts` (or
/// `fix wall/gran/region ... contacts`) dumped as `f_ID[1]` ... `f_ID[7]`:
/// [1] non-zero while the atom touches the wall, [2..4] the wall force on the
/// atom [N], [5..7] the contact point [m].
struct lammps_wall_columns {
    std::string fix_id;   ///< the fix ID (columns are `f_<fix_id>[k]`)
    particle_id wall_id;  ///< the id the wall contacts are given (contact_record::j)
};

/// Column names of a LAMMPS `dump custom` atom file. The defaults match
/// `dump atoms all custom N atoms.dump id radius x y z`.
struct lammps_atom_columns {
    std::string id = "id";                              ///< atom id
    std::string radius = "radius";                      ///< radius [m]
    std::array<std::string, 3> position{"x", "y", "z"}; ///< centre [m] (x y z, or xu yu zu)
    std::vector<lammps_wall_columns> walls;             ///< wall fixes whose contacts are dumped
};

/// Reads particles (and their wall contacts) from a LAMMPS `dump custom`
/// file, snapshot by snapshot. An id met twice in one snapshot fails.
class lammps_atom_reader {
public:
    /// Opens `path`.
    explicit lammps_atom_reader(std::string path, lammps_atom_columns columns = {})
        : dump_(std::move(path), "ATOMS"), names_(std::move(columns)) {}

    /// Moves to the next snapshot; false at the end of the file.
    bool next_snapshot() {
        if (!dump_.next_snapshot()) return false;
        id_ = dump_.require_column(names_.id);
        radius_ = dump_.require_column(names_.radius);
        for (int a = 0; a < 3; ++a) position_[a] = dump_.require_column(names_.position[a]);
        wall_columns_.clear();
        wall_names_.clear();
        for (const auto& wall : names_.walls) {
            std::array<std::size_t, 7> k{};
            std::array<std::string, 7> names;
            for (std::size_t c = 0; c < 7; ++c) {
                names[c] = "f_" + wall.fix_id + "[" + std::to_string(c + 1) + "]";
                k[c] = dump_.require_column(names[c]);
            }
            wall_columns_.push_back(k);
            wall_names_.push_back(names);
        }
        first_line_.clear();
        return true;
    }

    /// The next particle of the current snapshot; false at its end. Its wall
    /// contacts are then in wall_contacts().
    bool next(particle_record& out) {
        std::string_view line;
        if (!dump_.next_data_line(line)) return false;
        const auto& src = dump_.source();
        const auto& f = dump_.fields();
        out.id = detail::parse_id(src, f[id_], names_.id);
        const auto [it, fresh] = first_line_.emplace(out.id, src.line_number());
        if (!fresh)
            src.fail(f[id_].column, "duplicate atom id " + std::to_string(out.id) +
                                        " in one snapshot (first on line " +
                                        std::to_string(it->second) + ")");
        out.radius = detail::parse_double(src, f[radius_], names_.radius);
        if (!(out.radius > 0)) src.fail(f[radius_].column, "radius must be positive");
        for (int a = 0; a < 3; ++a)
            out.position[a] = detail::parse_double(src, f[position_[a]], names_.position[a]);
        out.max_normal_force.reset();
        out.active_flag.reset();
        wall_contacts_.clear();
        for (std::size_t w = 0; w < wall_columns_.size(); ++w) {
            const auto& k = wall_columns_[w];
            const auto& name = wall_names_[w];
            if (detail::parse_double(src, f[k[0]], name[0]) == 0) continue;
            vector3 force{}, point{};
            for (std::size_t a = 0; a < 3; ++a) {
                force[a] = detail::parse_double(src, f[k[1 + a]], name[1 + a]);
                point[a] = detail::parse_double(src, f[k[4 + a]], name[4 + a]);
            }
            contact_record c;
            c.i = out.id;
            c.j = names_.walls[w].wall_id;
            c.wall = true;
            const vector3 branch{point[0] - out.position[0], point[1] - out.position[1],
                                 point[2] - out.position[2]};
            const double length = detail::norm(branch);
            // The wall pushes the atom away from the contact point: the normal
            // force is the projection on the unit vector from the point to the centre.
            c.normal_force = length > 0 ? -detail::dot(force, branch) / length : detail::norm(force);
            vector3 tangential = force;
            if (length > 0)
                for (int a = 0; a < 3; ++a) tangential[a] += c.normal_force * branch[a] / length;
            c.tangential_force = detail::norm(tangential);
            c.tangential_on_i = tangential;
            c.branch = branch;
            c.overlap = out.radius - length;
            wall_contacts_.push_back(c);
        }
        return true;
    }

    /// The wall contacts of the particle last read (empty when it touches none).
    const std::vector<contact_record>& wall_contacts() const noexcept { return wall_contacts_; }
    /// Timestep of the current snapshot.
    std::int64_t timestep() const noexcept { return dump_.timestep(); }
    /// Box of the current snapshot [m].
    const box_bounds& box() const noexcept { return dump_.box(); }
    /// Number of atoms the current snapshot announced.
    std::int64_t announced_atoms() const noexcept { return dump_.announced(); }
    /// The path being read.
    const std::string& path() const noexcept { return dump_.source().path(); }

private:
    detail::dump_snapshot_reader dump_;
    lammps_atom_columns names_;
    std::size_t id_ = 0, radius_ = 0;
    std::array<std::size_t, 3> position_{};
    std::vector<std::array<std::size_t, 7>> wall_columns_;
    std::vector<std::array<std::string, 7>> wall_names_;
    std::vector<contact_record> wall_contacts_;
    std::unordered_map<particle_id, std::size_t> first_line_;
};

/// The particles of one atom-dump snapshot and the wall contacts dumped with them.
struct lammps_atom_snapshot {
    particle_table particles;                 ///< every atom of the snapshot
    std::vector<contact_record> wall_contacts;  ///< their wall contacts (contact_record::wall)
};

/// Reads the rest of the current snapshot of `atoms` (call next_snapshot() first).
inline lammps_atom_snapshot read_atom_snapshot(lammps_atom_reader& atoms) {
    lammps_atom_snapshot out;
    particle_record p;
    while (atoms.next(p)) {
        out.particles.add(p);
        out.wall_contacts.insert(out.wall_contacts.end(), atoms.wall_contacts().begin(),
                                 atoms.wall_contacts().end());
    }
    return out;
}

}  // namespace io
}  // namespace crushprob

#endif
