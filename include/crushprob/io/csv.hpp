#ifndef CRUSHPROB_IO_CSV_HPP
#define CRUSHPROB_IO_CSV_HPP

/// \file
/// Streaming readers of per-contact and per-particle CSV tables, the layout
/// the bundled DEM kernel writes (`contacts_K.csv`, `particles_K.csv`).

#include <crushprob/io/detail/fields.hpp>
#include <crushprob/io/detail/line_source.hpp>
#include <crushprob/io/parse_error.hpp>
#include <crushprob/io/records.hpp>

#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

namespace crushprob {
namespace io {

namespace detail {

/// Reads and indexes the header line of a CSV table.
inline column_index read_csv_header(line_source& source, std::vector<field>& fields) {
    std::string_view line;
    if (!source.next(line))
        throw parse_error(source_location{source.path(), 1, 0}, "empty file: expected a header line");
    split_csv(line, fields);
    return column_index(source, fields);
}

/// Splits the next data line into `fields`, requiring `width` of them; false at the end.
inline bool next_csv_line(line_source& source, std::vector<field>& fields, std::size_t width) {
    std::string_view line;
    if (!source.next(line)) return false;
    split_csv(line, fields);
    require_field_count(source, fields, width);
    return true;
}

}  // namespace detail

/// The fields of a contact record, to ask a reader where one was read.
enum class contact_field { i, j, normal_force, tangential_force, overlap, branch, wall };

/// Options of contact_csv_reader.
struct contact_csv_options {
    /// Parse the optional columns (tangential force, overlap, branch, wall)
    /// when the header has them. Turning it off skips their conversion, which
    /// roughly halves the reading time of a full kernel table when only the
    /// maximum normal forces are wanted; the wall flag is still read.
    bool read_optional_fields = true;
};

/// Reads a per-contact CSV table one contact at a time.
///
/// The first line is the header. Required columns: `i`, `j`,
/// `normal_force_N` [N]. Optional: `tangential_force_N` [N], `overlap_m` [m],
/// `branch_x_m`, `branch_y_m`, `branch_z_m` [m] (all three or none), and
/// `wall`: 0 for a particle–particle contact, a positive integer for a
/// particle–wall contact. The bundled kernel writes the wall's number there
/// (1..6 for x_min, x_max, y_min, y_max, z_min, z_max) and j = -1; a table
/// that uses a 0/1 flag instead puts the wall's id in j. The record's `j` is
/// the wall's id either way: j when it is non-negative, else the wall column.
/// Other columns are allowed and ignored. Every data line must have as many
/// fields as the header.
class contact_csv_reader {
public:
    /// Opens `path` and reads its header; throws parse_error when the header
    /// lacks a required column, file_error when the file cannot be opened.
    explicit contact_csv_reader(std::string path, contact_csv_options options = {})
        : source_(std::move(path)), options_(options) {
        const detail::column_index header = detail::read_csv_header(source_, fields_);
        width_ = header.size();
        const std::size_t at = source_.line_number();
        i_ = header.require(source_, at, "i");
        j_ = header.require(source_, at, "j");
        normal_ = header.require(source_, at, "normal_force_N");
        tangential_ = header.find("tangential_force_N");
        overlap_ = header.find("overlap_m");
        wall_ = header.find("wall");
        const auto bx = header.find("branch_x_m"), by = header.find("branch_y_m"),
                   bz = header.find("branch_z_m");
        if (bx || by || bz) {
            branch_ = {header.require(source_, at, "branch_x_m"),
                       header.require(source_, at, "branch_y_m"),
                       header.require(source_, at, "branch_z_m")};
            has_branch_ = true;
        }
    }

    /// Reads the next contact into `out`; false at the end of the file.
    /// Throws parse_error on a malformed line.
    bool next(contact_record& out) {
        if (!detail::next_csv_line(source_, fields_, width_)) return false;
        out.i = detail::parse_id(source_, fields_[i_], "i");
        out.j = detail::parse_id(source_, fields_[j_], "j");
        out.normal_force = detail::parse_double(source_, fields_[normal_], "normal_force_N");
        out.wall = false;
        if (wall_) {
            const auto& f = fields_[*wall_];
            const particle_id wall = detail::parse_id(source_, f, "wall");
            if (wall < 0) source_.fail(f.column, "field 'wall' must be 0 or a positive wall number");
            out.wall = wall > 0;
            // The kernel writes j = -1 and the wall's number (1..6) in this
            // column; tables with a 0/1 flag carry the wall's id in j.
            if (out.wall && out.j < 0) out.j = wall;
        }
        out.tangential_force.reset();
        out.tangential_on_i.reset();
        out.overlap.reset();
        out.branch.reset();
        if (!options_.read_optional_fields) return true;
        if (tangential_)
            out.tangential_force =
                detail::parse_double(source_, fields_[*tangential_], "tangential_force_N");
        if (overlap_) out.overlap = detail::parse_double(source_, fields_[*overlap_], "overlap_m");
        if (has_branch_)
            out.branch = vector3{detail::parse_double(source_, fields_[branch_[0]], "branch_x_m"),
                                 detail::parse_double(source_, fields_[branch_[1]], "branch_y_m"),
                                 detail::parse_double(source_, fields_[branch_[2]], "branch_z_m")};
        return true;
    }

    /// Throws parse_error at the column of `which` in the line last read
    /// (used by the reduction to report an unknown particle id).
    [[noreturn]] void fail_at(contact_field which, const std::string& what) const {
        source_.fail(fields_[column_of(which)].column, what);
    }

    /// Whether the table carries branch vectors.
    bool has_branch() const noexcept { return has_branch_; }
    /// Whether the table has a wall column.
    bool has_wall_flag() const noexcept { return wall_.has_value(); }
    /// The path being read.
    const std::string& path() const noexcept { return source_.path(); }

private:
    std::size_t column_of(contact_field which) const {
        switch (which) {
            case contact_field::i: return i_;
            case contact_field::j: return j_;
            case contact_field::normal_force: return normal_;
            case contact_field::tangential_force: return tangential_.value_or(normal_);
            case contact_field::overlap: return overlap_.value_or(normal_);
            case contact_field::branch: return has_branch_ ? branch_[0] : normal_;
            case contact_field::wall: return wall_.value_or(j_);
        }
        return i_;
    }

    detail::line_source source_;
    contact_csv_options options_;
    std::vector<detail::field> fields_;
    std::size_t width_ = 0;
    std::size_t i_ = 0, j_ = 0, normal_ = 0;
    std::optional<std::size_t> tangential_, overlap_, wall_;
    std::array<std::size_t, 3> branch_{};
    bool has_branch_ = false;
};

/// Reads a per-particle CSV table one particle at a time.
///
/// Required columns: `id`, `radius_m` [m], `x_m`, `y_m`, `z_m` [m].
/// Optional: `max_normal_force_N` [N], `active` (0/1, kept as read).
/// A particle id met twice fails at the second occurrence, naming the first.
class particle_csv_reader {
public:
    /// Opens `path` and reads its header.
    explicit particle_csv_reader(std::string path) : source_(std::move(path)) {
        const detail::column_index header = detail::read_csv_header(source_, fields_);
        width_ = header.size();
        const std::size_t at = source_.line_number();
        id_ = header.require(source_, at, "id");
        radius_ = header.require(source_, at, "radius_m");
        position_ = {header.require(source_, at, "x_m"), header.require(source_, at, "y_m"),
                     header.require(source_, at, "z_m")};
        max_force_ = header.find("max_normal_force_N");
        active_ = header.find("active");
    }

    /// Reads the next particle; false at the end of the file.
    bool next(particle_record& out) {
        if (!detail::next_csv_line(source_, fields_, width_)) return false;
        out.id = detail::parse_id(source_, fields_[id_], "id");
        const auto [it, fresh] = first_line_.emplace(out.id, source_.line_number());
        if (!fresh)
            source_.fail(fields_[id_].column, "duplicate particle id " + std::to_string(out.id) +
                                                  " (first on line " +
                                                  std::to_string(it->second) + ")");
        out.radius = detail::parse_double(source_, fields_[radius_], "radius_m");
        if (!(out.radius > 0))
            source_.fail(fields_[radius_].column, "field 'radius_m' must be positive");
        out.position = {detail::parse_double(source_, fields_[position_[0]], "x_m"),
                        detail::parse_double(source_, fields_[position_[1]], "y_m"),
                        detail::parse_double(source_, fields_[position_[2]], "z_m")};
        out.max_normal_force.reset();
        out.active_flag.reset();
        if (max_force_)
            out.max_normal_force =
                detail::parse_double(source_, fields_[*max_force_], "max_normal_force_N");
        if (active_) out.active_flag = detail::parse_flag(source_, fields_[*active_], "active");
        return true;
    }

    /// The path being read.
    const std::string& path() const noexcept { return source_.path(); }

private:
    detail::line_source source_;
    std::vector<detail::field> fields_;
    std::size_t width_ = 0;
    std::size_t id_ = 0, radius_ = 0;
    std::array<std::size_t, 3> position_{};
    std::optional<std::size_t> max_force_, active_;
    std::unordered_map<particle_id, std::size_t> first_line_;
};

}  // namespace io
}  // namespace crushprob

#endif
