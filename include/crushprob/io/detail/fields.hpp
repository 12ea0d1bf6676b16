#ifndef CRUSHPROB_IO_DETAIL_FIELDS_HPP
#define CRUSHPROB_IO_DETAIL_FIELDS_HPP

/// \file
/// Splitting a line into fields and converting fields to numbers, with the
/// position of every field kept so that an error can name its column.

#include <crushprob/io/detail/line_source.hpp>
#include <crushprob/io/records.hpp>

#include <charconv>
#include <cmath>
#include <cstring>
#include <optional>
#include <string>
#include <string_view>
#include <system_error>
#include <unordered_map>
#include <vector>

namespace crushprob {
namespace io {
namespace detail {

/// One field of a line and the 1-based character column where it starts.
struct field {
    std::string_view text;
    std::size_t column = 0;
};

inline bool is_blank(char c) { return c == ' ' || c == '\t'; }

/// Splits a comma-separated line; spaces around a field are not part of it.
inline void split_csv(std::string_view line, std::vector<field>& out) {
    out.clear();
    std::size_t start = 0;
    for (;;) {
        const void* comma = std::memchr(line.data() + start, ',', line.size() - start);
        const std::size_t stop =
            comma ? std::size_t(static_cast<const char*>(comma) - line.data()) : line.size();
        std::size_t a = start, b = stop;
        while (a < b && is_blank(line[a])) ++a;
        while (b > a && is_blank(line[b - 1])) --b;
        out.push_back(field{line.substr(a, b - a), a + 1});
        if (!comma) return;
        start = stop + 1;
    }
}

/// Splits a line on runs of spaces and tabs (the layout of LAMMPS dumps).
inline void split_whitespace(std::string_view line, std::vector<field>& out) {
    out.clear();
    const char* const begin = line.data();
    const char* const end = begin + line.size();
    const char* p = begin;
    // Raw pointers rather than substr(): this loop sees every byte of a dump.
    while (p != end) {
        while (p != end && is_blank(*p)) ++p;
        if (p == end) break;
        const char* start = p;
        while (p != end && !is_blank(*p)) ++p;
        out.push_back(field{std::string_view(start, std::size_t(p - start)),
                            std::size_t(start - begin) + 1});
    }
}

inline std::string in_quotes(std::string_view s) { return "'" + std::string(s) + "'"; }

/// A finite double; anything else (empty, trailing text, inf, nan) fails with
/// the field's name and column.
inline double parse_double(const line_source& src, const field& f, std::string_view name) {
    const char* first = f.text.data();
    const char* last = first + f.text.size();
    // from_chars rejects a leading '+', which printf-style writers may emit.
    if (first != last && *first == '+') ++first;
    double value = 0;
    const auto result = std::from_chars(first, last, value);
    if (f.text.empty())
        src.fail(f.column, "field '" + std::string(name) + "' is empty");
    if (result.ec != std::errc() || result.ptr != last)
        src.fail(f.column, "field '" + std::string(name) + "': " + in_quotes(f.text) +
                               " is not a number");
    if (!std::isfinite(value))
        src.fail(f.column, "field '" + std::string(name) + "': " + in_quotes(f.text) +
                               " is not finite");
    return value;
}

/// An integer id. Text like "12.0" is accepted (LIGGGHTS and LAMMPS print
/// local values as doubles); exponent forms are refused because "%g" has
/// already rounded them ("1.23457e+06" names one of several atoms).
inline particle_id parse_id(const line_source& src, const field& f, std::string_view name) {
    const char* first = f.text.data();
    const char* last = first + f.text.size();
    particle_id value = 0;
    const auto result = std::from_chars(first, last, value);
    bool ok = result.ec == std::errc() && first != last;
    if (ok && result.ptr != last) {
        ok = *result.ptr == '.';
        for (const char* p = result.ptr + 1; ok && p < last; ++p) ok = *p == '0';
    }
    if (!ok) {
        std::string what = "field '" + std::string(name) + "': " + in_quotes(f.text) +
                           " is not an integer id";
        if (f.text.find_first_of("eE") != std::string_view::npos)
            what += " (an exponent means the writer rounded it: print ids with an integer "
                    "format, e.g. LAMMPS dump_modify format)";
        src.fail(f.column, what);
    }
    return value;
}

/// A 0/1 flag.
inline bool parse_flag(const line_source& src, const field& f, std::string_view name) {
    if (f.text == "0" || f.text == "0.0") return false;
    if (f.text == "1" || f.text == "1.0") return true;
    src.fail(f.column, "field '" + std::string(name) + "': " + in_quotes(f.text) +
                           " is not a 0/1 flag");
}

/// Position of each named column of a header, refusing duplicate names.
class column_index {
public:
    column_index() = default;

    /// Indexes `names`; a name met twice fails at its second column.
    column_index(const line_source& src, const std::vector<field>& names) {
        for (std::size_t k = 0; k < names.size(); ++k) {
            const auto [it, fresh] = position_.emplace(std::string(names[k].text), k);
            if (!fresh)
                src.fail(names[k].column, "column name " + in_quotes(names[k].text) +
                                              " appears twice in the header");
        }
        count_ = names.size();
    }

    /// The 0-based position of `name`, if the header has it.
    std::optional<std::size_t> find(const std::string& name) const {
        const auto it = position_.find(name);
        if (it == position_.end()) return std::nullopt;
        return it->second;
    }

    /// The 0-based position of `name`; fails at the header line when absent.
    std::size_t require(const line_source& src, std::size_t header_line,
                        const std::string& name) const {
        if (auto k = find(name)) return *k;
        throw parse_error(source_location{src.path(), header_line, 1},
                          "header lacks required column " + in_quotes(name) +
                              " (is the header missing or misspelt?)");
    }

    /// Number of columns in the header.
    std::size_t size() const noexcept { return count_; }

private:
    std::unordered_map<std::string, std::size_t> position_;
    std::size_t count_ = 0;
};

/// Fails unless the line has exactly the header's number of fields; a short
/// line is reported as possibly truncated.
inline void require_field_count(const line_source& src, const std::vector<field>& fields,
                                std::size_t expected) {
    if (fields.size() == expected) return;
    const std::size_t column = fields.size() > expected ? fields[expected].column : 0;
    src.fail(column, "expected " + std::to_string(expected) + " fields, found " +
                         std::to_string(fields.size()) +
                         (fields.size() < expected ? " (truncated line?)" : ""));
}

/// The branch vector `to - from`, taking the nearest periodic image on each
/// periodic axis of `box`.
inline vector3 minimum_image(const vector3& from, const vector3& to, const box_bounds& box) {
    vector3 d{};
    for (int a = 0; a < 3; ++a) {
        d[a] = to[a] - from[a];
        if (box.periodic[a]) {
            const double length = box.upper[a] - box.lower[a];
            d[a] -= length * std::round(d[a] / length);
        }
    }
    return d;
}

inline double dot(const vector3& a, const vector3& b) {
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

inline double norm(const vector3& a) { return std::sqrt(dot(a, a)); }

}  // namespace detail
}  // namespace io
}  // namespace crushprob

#endif
