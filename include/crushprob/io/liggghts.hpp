#ifndef CRUSHPROB_IO_LIGGGHTS_HPP
#define CRUSHPROB_IO_LIGGGHTS_HPP

/// \file
/// Streaming reader of LIGGGHTS `compute pair/gran/local` (particle–particle)
/// and `compute wall/gran/local` (particle–mesh-wall) data written with
/// `dump local` (LIGGGHTS 3.x).
///
/// Both computes write their values in a fixed order whatever the order of
/// the keywords on their command line (compute_pair_gran_local.cpp, which
/// implements both): pos (6), vel (6), id (3), force (3, the total contact
/// force), force_normal (3), force_tangential (3), torque (3), history (as
/// many values as the pair or wall style keeps, 3 for tangential history),
/// contactArea (1), delta (1, the overlap), heatFlux (1). With no keyword
/// they write pos vel id force torque history contactArea. The dump names the
/// columns `c_ID[1]`, `c_ID[2]`, ..., so the reader needs the keywords to know
/// which is which: liggghts_layout does that arithmetic.
///
/// What the values are differs between the two computes (liggghts_contacts):
///
/// | values | pair/gran/local | wall/gran/local |
/// |---|---|---|
/// | pos | centre of the first, centre of the second particle [m] | contact point on the wall, centre of the particle [m] |
/// | vel | velocities of both particles [m/s] | wall velocity at the contact, particle velocity [m/s] |
/// | id | id of the first, id of the second particle, periodic-image flag (0/1) | index of the mesh within the fix wall/gran (0-based), triangle id, particle id |
/// | force, force_normal, force_tangential | on the first particle [N] | on the particle [N] |
/// | delta | overlap r_i + r_j - distance [m] | overlap r - distance to the contact point [m] |
///
/// The normal force is |force_normal| when dumped, else |F·n| with n the unit
/// vector from the (first) particle's centre to the other centre or to the
/// contact point (minimum image across periodic faces: positions are dumped
/// remapped into the box); the tangential force is |force_tangential| or
/// |F - (F·n) n|. `force` is the force on the (first) particle, so
/// F - (F·n) n is also kept as the tangential vector on i
/// (contact_record::tangential_on_i) for the Love–Weber stress.
///
/// The file does not say which compute wrote it. A pair/gran/local dump
/// carries a 0/1 flag where wall/gran/local puts the particle id, so the pair
/// reader refuses a third id value other than 0 or 1 (file, line, column,
/// and the advice to read the file as wall contacts); a wall dump whose
/// particles all have ids 0 and 1 passes that check unnoticed, and a pair
/// dump read as wall contacts is noticed only when its ids are not in the
/// particle table.

#include <crushprob/core/error.hpp>
#include <crushprob/io/csv.hpp>
#include <crushprob/io/detail/dump_snapshot.hpp>
#include <crushprob/io/detail/fields.hpp>
#include <crushprob/io/records.hpp>

#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace crushprob {
namespace io {

/// Where each quantity of a `compute pair/gran/local` (or wall/gran/local) sits (0-based offsets
/// within the compute's values), computed from the keywords it was given.
struct liggghts_layout {
    std::optional<std::size_t> pos;               ///< both centres (6 values) [m]
    std::optional<std::size_t> vel;               ///< both velocities (6) [m/s]
    std::optional<std::size_t> id;                ///< both ids and a periodic-image flag (3)
    std::optional<std::size_t> force;             ///< contact force on the first particle (3) [N]
    std::optional<std::size_t> force_normal;      ///< its normal part (3) [N]
    std::optional<std::size_t> force_tangential;  ///< its tangential part (3) [N]
    std::optional<std::size_t> torque;            ///< torque / diameter (3) [N]
    std::optional<std::size_t> history;           ///< pair style history values
    std::optional<std::size_t> contact_area;      ///< contact area (1) [m^2]
    std::optional<std::size_t> delta;             ///< overlap (1) [m]
    std::size_t values = 0;                       ///< number of values per contact

    /// The layout for the given keywords (any order, as on the compute's
    /// command line; empty = the LIGGGHTS default set) and the number of
    /// history values of the pair style. Throws invalid_parameter on an
    /// unknown keyword.
    static liggghts_layout from_keywords(const std::vector<std::string>& keywords,
                                         std::size_t history_values = 3) {
        bool want[11] = {};
        static const char* const names[11] = {"pos",    "vel",     "id",          "force",
                                              "force_normal", "force_tangential", "torque",
                                              "history", "contactArea", "delta", "heatFlux"};
        if (keywords.empty()) {
            for (int k : {0, 1, 2, 3, 6, 7, 8}) want[k] = true;
        }
        for (const auto& keyword : keywords) {
            bool known = false;
            for (int k = 0; k < 11; ++k)
                if (keyword == names[k]) want[k] = known = true;
            if (!known)
                throw invalid_parameter("crushprob: liggghts_layout: parameter 'keywords' "
                                        "must be pair/gran/local keywords, got '" + keyword + "'");
        }
        const std::size_t sizes[11] = {6, 6, 3, 3, 3, 3, 3, history_values, 1, 1, 1};
        std::optional<std::size_t>* slots[11] = {nullptr};
        liggghts_layout out;
        slots[0] = &out.pos;
        slots[1] = &out.vel;
        slots[2] = &out.id;
        slots[3] = &out.force;
        slots[4] = &out.force_normal;
        slots[5] = &out.force_tangential;
        slots[6] = &out.torque;
        slots[7] = &out.history;
        slots[8] = &out.contact_area;
        slots[9] = &out.delta;
        std::size_t offset = 0;
        for (int k = 0; k < 11; ++k) {
            if (!want[k]) continue;
            if (slots[k]) *slots[k] = offset;
            offset += sizes[k];
        }
        out.values = offset;
        return out;
    }
};

/// Which LIGGGHTS compute wrote a `dump local` file.
enum class liggghts_contacts {
    pair,  ///< `compute pair/gran/local`: particle–particle contacts
    wall   ///< `compute wall/gran/local`: particle–wall contacts of a mesh `fix wall/gran`
};

/// Reads contacts from a LIGGGHTS `dump local` of `compute pair/gran/local`
/// or `compute wall/gran/local`, snapshot by snapshot. The compute must have
/// been given `id` and either `force_normal` or both `pos` and `force`.
///
/// Wall contacts come out with contact_record::wall set, i the particle id,
/// j the index of the mesh within the fix wall/gran (0 for the first mesh of
/// its `meshes` list), and the branch vector from the particle's centre to
/// the contact point when `pos` was dumped. A mesh is one wall; the triangle
/// id is not kept.
class liggghts_local_reader {
public:
    /// \param path        the dump file
    /// \param compute_id  the compute's ID (columns are `c_<compute_id>[k]`)
    /// \param layout      the compute's keywords, see liggghts_layout
    /// \param kind        which compute wrote the file (pair/gran/local by default)
    ///
    /// Throws invalid_parameter when the layout lacks `id` or a way to the
    /// normal force, file_error when the file cannot be opened.
    liggghts_local_reader(std::string path, std::string compute_id, liggghts_layout layout,
                          liggghts_contacts kind = liggghts_contacts::pair)
        : dump_(std::move(path), "ENTRIES"), compute_id_(std::move(compute_id)), layout_(layout),
          kind_(kind) {
        if (!layout_.id || !(layout_.force_normal || (layout_.pos && layout_.force)))
            throw invalid_parameter("crushprob: liggghts_local_reader: parameter 'layout' must "
                                    "include id and either force_normal or pos and force");
    }

    /// Moves to the next snapshot; false at the end of the file.
    bool next_snapshot() {
        if (!dump_.next_snapshot()) return false;
        column_.assign(layout_.values, 0);
        names_.clear();
        for (std::size_t k = 0; k < layout_.values; ++k) {
            names_.push_back("c_" + compute_id_ + "[" + std::to_string(k + 1) + "]");
            column_[k] = dump_.require_column(names_.back());
        }
        return true;
    }

    /// The next contact of the current snapshot; false at its end. Throws
    /// parse_error on a malformed line, and on a pair/gran/local line whose
    /// periodic-image flag is not 0 or 1 (a wall/gran/local line, most likely).
    bool next(contact_record& out) {
        std::string_view line;
        if (!dump_.next_data_line(line)) return false;
        const std::size_t ids = *layout_.id;
        out.wall = kind_ == liggghts_contacts::wall;
        if (out.wall) {
            out.i = id(ids + 2);
            out.j = id(ids);
            if (out.j < 0) dump_.source().fail(field(ids).column, "the mesh index '" + name(ids) +
                                                                      "' must be non-negative");
        } else {
            out.i = id(ids);
            out.j = id(ids + 1);
            const particle_id image = id(ids + 2);
            if (image != 0 && image != 1)
                dump_.source().fail(
                    field(ids + 2).column,
                    "'" + name(ids + 2) + "' is " + std::to_string(image) +
                        ", not the 0/1 periodic-image flag of compute pair/gran/local; a "
                        "compute wall/gran/local dump has the particle id there: read it with "
                        "liggghts_contacts::wall");
        }
        out.branch.reset();
        out.overlap.reset();
        out.tangential_force.reset();
        out.tangential_on_i.reset();
        if (layout_.pos) {
            // pair: the two centres; wall: the contact point, then the centre
            const vector3 first = vec(*layout_.pos), second = vec(*layout_.pos + 3);
            out.branch = out.wall ? detail::minimum_image(second, first, dump_.box())
                                  : detail::minimum_image(first, second, dump_.box());
        }
        if (layout_.force_normal) {
            out.normal_force = detail::norm(vec(*layout_.force_normal));
        } else {
            const vector3 force = vec(*layout_.force);
            const double length = detail::norm(*out.branch);
            if (!(length > 0))
                dump_.source().fail(field(*layout_.pos).column,
                                    out.wall ? "the contact point is the particle's centre: no "
                                               "contact normal"
                                             : "the two centres coincide: no contact normal");
            // `force` acts on the (first) particle and pushes it away from
            // the other body (checked on LIGGGHTS 3.8 dumps of both computes),
            // so its projection on the branch towards that body is -N.
            const double along = detail::dot(force, *out.branch) / length;
            out.normal_force = std::abs(along);
            vector3 tangential = force;
            for (int a = 0; a < 3; ++a) tangential[a] -= along * (*out.branch)[a] / length;
            out.tangential_force = detail::norm(tangential);
            out.tangential_on_i = tangential;
        }
        if (layout_.force_tangential) out.tangential_force = detail::norm(vec(*layout_.force_tangential));
        if (layout_.delta) out.overlap = value(*layout_.delta);
        return true;
    }

    /// Throws parse_error at the column of `which` in the line last read.
    [[noreturn]] void fail_at(contact_field which, const std::string& what) const {
        const bool wall = kind_ == liggghts_contacts::wall;
        const std::size_t offset = which == contact_field::j ? (wall ? 0 : 1) : (wall ? 2 : 0);
        dump_.source().fail(field(*layout_.id + offset).column, what);
    }

    /// Timestep of the current snapshot.
    std::int64_t timestep() const noexcept { return dump_.timestep(); }
    /// Box of the current snapshot [m].
    const box_bounds& box() const noexcept { return dump_.box(); }
    /// The path being read.
    const std::string& path() const noexcept { return dump_.source().path(); }
    /// Which compute the reader takes the file to come from.
    liggghts_contacts kind() const noexcept { return kind_; }

private:
    const std::string& name(std::size_t k) const { return names_[k]; }
    const detail::field& field(std::size_t k) const { return dump_.fields()[column_[k]]; }
    double value(std::size_t k) const { return detail::parse_double(dump_.source(), field(k), name(k)); }
    particle_id id(std::size_t k) const { return detail::parse_id(dump_.source(), field(k), name(k)); }
    vector3 vec(std::size_t k) const { return {value(k), value(k + 1), value(k + 2)}; }

    detail::dump_snapshot_reader dump_;
    std::string compute_id_;
    liggghts_layout layout_;
    liggghts_contacts kind_;
    std::vector<std::size_t> column_;
    std::vector<std::string> names_;
};

}  // namespace io
}  // namespace crushprob

#endif
