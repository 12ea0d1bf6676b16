#ifndef CRUSHPROB_IO_DETAIL_DUMP_SNAPSHOT_HPP
#define CRUSHPROB_IO_DETAIL_DUMP_SNAPSHOT_HPP

/// \file
/// The snapshot framing shared by LAMMPS and LIGGGHTS text dumps:
///
///     [ITEM: UNITS / ITEM: TIME and their values, skipped]
///     ITEM: TIMESTEP
///     <step>
///     ITEM: NUMBER OF ENTRIES        (or NUMBER OF ATOMS)
///     <n>
///     ITEM: BOX BOUNDS ff ff ff      (orthogonal; pp marks a periodic axis)
///     <xlo> <xhi>
///     <ylo> <yhi>
///     <zlo> <zhi>
///     ITEM: ENTRIES <names...>       (or ATOMS <names...>)
///     n data lines

#include <crushprob/io/detail/fields.hpp>
#include <crushprob/io/detail/line_source.hpp>
#include <crushprob/io/records.hpp>

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace crushprob {
namespace io {
namespace detail {

/// Walks the snapshots of a dump whose data section is named `section`
/// ("ENTRIES" or "ATOMS"), handing out the data lines split on blanks.
class dump_snapshot_reader {
public:
    dump_snapshot_reader(std::string path, std::string section)
        : source_(std::move(path)), section_(std::move(section)) {}

    /// Reads the next snapshot header; false at a clean end of file. Data
    /// lines of the current snapshot that were not read are skipped (counted,
    /// so a short snapshot is still an error).
    bool next_snapshot() {
        while (remaining_ > 0) {
            std::string_view line;
            if (!next_data_line(line)) break;
        }
        std::string_view line;
        if (!source_.next(line)) return false;
        // dump_modify units/time yes put these items first; they describe
        // the snapshot and carry no data the readers need.
        while (line == "ITEM: UNITS" || line == "ITEM: TIME") {
            const std::string item(line);
            if (!source_.next(line)) fail_eof("the value of '" + item + "'");
            if (!source_.next(line)) fail_eof("ITEM: TIMESTEP");
        }
        expect_item(line, "ITEM: TIMESTEP");
        timestep_ = read_count_line("timestep");
        if (!source_.next(line)) fail_eof("ITEM: NUMBER OF ...");
        const std::string count_item = section_ == "ATOMS" ? "ITEM: NUMBER OF ATOMS"
                                                           : "ITEM: NUMBER OF ENTRIES";
        expect_item(line, count_item);
        announced_ = read_count_line("count");
        if (!source_.next(line)) fail_eof("ITEM: BOX BOUNDS");
        expect_item(line, "ITEM: BOX BOUNDS");
        split_whitespace(line, fields_);
        // Old LAMMPS versions wrote no boundary flags: no axis is periodic then.
        if (fields_.size() != 6 && fields_.size() != 3)
            source_.fail(0, "expected 'ITEM: BOX BOUNDS' with three boundary flags (an "
                            "orthogonal box; triclinic dumps are not supported)");
        for (int a = 0; a < 3; ++a)
            box_.periodic[a] = fields_.size() == 6 && fields_[3 + std::size_t(a)].text == "pp";
        static const char* const lo_names[3] = {"xlo", "ylo", "zlo"};
        static const char* const hi_names[3] = {"xhi", "yhi", "zhi"};
        for (int a = 0; a < 3; ++a) {
            if (!source_.next(line)) fail_eof("box bounds");
            split_whitespace(line, fields_);
            if (fields_.size() != 2)
                source_.fail(0, "expected two box bounds, found " + std::to_string(fields_.size()));
            box_.lower[a] = parse_double(source_, fields_[0], lo_names[a]);
            box_.upper[a] = parse_double(source_, fields_[1], hi_names[a]);
        }
        if (!source_.next(line)) fail_eof("ITEM: " + section_);
        const std::string data_item = "ITEM: " + section_;
        expect_item(line, data_item);
        split_whitespace(line.substr(data_item.size()), fields_);
        // Columns are reported at their place in the full line.
        for (auto& f : fields_) f.column += data_item.size();
        if (fields_.empty()) source_.fail(0, "'" + data_item + "' names no columns");
        header_line_ = source_.line_number();
        columns_ = column_index(source_, fields_);
        column_names_.clear();
        for (const auto& f : fields_) column_names_.emplace_back(f.text);
        remaining_ = announced_;
        return true;
    }

    /// The next data line of the current snapshot, split; false once the
    /// announced count has been read. A file that ends early fails.
    bool next_data_line(std::string_view& line) {
        if (remaining_ == 0) return false;
        if (!source_.next(line))
            throw parse_error(source_location{source_.path(), source_.line_number() + 1, 0},
                              "file ends inside the snapshot of timestep " +
                                  std::to_string(timestep_) + ": " + std::to_string(announced_) +
                                  " lines announced, " +
                                  std::to_string(announced_ - remaining_) + " found");
        --remaining_;
        split_whitespace(line, fields_);
        if (!fields_.empty() && fields_[0].text == "ITEM:")
            source_.fail(1, "snapshot of timestep " + std::to_string(timestep_) + " announced " +
                                std::to_string(announced_) + " lines but a new item starts after " +
                                std::to_string(announced_ - remaining_ - 1));
        require_field_count(source_, fields_, columns_.size());
        return true;
    }

    /// The fields of the data line last read.
    const std::vector<field>& fields() const noexcept { return fields_; }
    /// The column names of the current snapshot.
    const column_index& columns() const noexcept { return columns_; }
    /// The column names in order.
    const std::vector<std::string>& column_names() const noexcept { return column_names_; }
    /// The 0-based column of `name`; fails at the ITEM line when absent.
    std::size_t require_column(const std::string& name) const {
        return columns_.require(source_, header_line_, name);
    }
    /// The timestep of the current snapshot.
    std::int64_t timestep() const noexcept { return timestep_; }
    /// The number of data lines announced by the current snapshot.
    std::int64_t announced() const noexcept { return announced_; }
    /// The box of the current snapshot [m].
    const box_bounds& box() const noexcept { return box_; }
    /// The underlying line source (for its path, line number and fail()).
    const line_source& source() const noexcept { return source_; }

private:
    void expect_item(std::string_view line, const std::string& item) {
        if (line.substr(0, item.size()) != item)
            source_.fail(1, "expected '" + item + "', found " + in_quotes(line.substr(0, 60)));
    }

    std::int64_t read_count_line(const char* what) {
        std::string_view line;
        if (!source_.next(line)) fail_eof(what);
        split_whitespace(line, fields_);
        if (fields_.size() != 1)
            source_.fail(0, std::string("expected one integer (") + what + "), found " +
                                std::to_string(fields_.size()) + " fields");
        const std::int64_t value = parse_id(source_, fields_[0], what);
        if (value < 0) source_.fail(fields_[0].column, std::string(what) + " is negative");
        return value;
    }

    [[noreturn]] void fail_eof(const std::string& expected) const {
        throw parse_error(source_location{source_.path(), source_.line_number() + 1, 0},
                          "file ends inside a snapshot header, expected " + expected);
    }

    line_source source_;
    std::string section_;
    std::vector<field> fields_;
    column_index columns_;
    std::vector<std::string> column_names_;
    std::size_t header_line_ = 0;
    std::int64_t timestep_ = 0;
    std::int64_t announced_ = 0;
    std::int64_t remaining_ = 0;
    box_bounds box_{};
};

}  // namespace detail
}  // namespace io
}  // namespace crushprob

#endif
