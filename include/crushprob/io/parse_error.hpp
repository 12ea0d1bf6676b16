#ifndef CRUSHPROB_IO_PARSE_ERROR_HPP
#define CRUSHPROB_IO_PARSE_ERROR_HPP

/// \file
/// The exception every crushprob reader throws on malformed input.

#include <cstddef>
#include <stdexcept>
#include <string>

namespace crushprob {
namespace io {

/// A place in an input file: 1-based line and 1-based character column.
/// Column 0 means "the whole line" (for example a line with too few fields).
struct source_location {
    std::string file;         ///< path as given to the reader
    std::size_t line = 0;     ///< 1-based line number
    std::size_t column = 0;   ///< 1-based character column of the offending field, 0 for the line
};

/// Thrown when an input file does not have the documented layout: a missing
/// or incomplete header, a line with the wrong number of fields (a truncated
/// line included), a field that is not a number, an atom id that no particle
/// carries, a duplicate particle id, a snapshot cut short.
///
/// It derives from std::runtime_error, not from crushprob::invalid_parameter:
/// a bad file is a fact about the data met at run time, not a caller passing
/// an argument outside its documented domain. The message has the form
/// `crushprob::io: FILE:LINE:COLUMN: what` (the compiler convention, so editors
/// jump to it), and the three parts are also available separately.
class parse_error : public std::runtime_error {
public:
    /// \param where  the file, line and column of the fault
    /// \param what   a description naming the field and the offending text
    parse_error(source_location where, const std::string& what)
        : std::runtime_error(format(where, what)), where_(std::move(where)) {}

    /// The path of the file being read.
    const std::string& file() const noexcept { return where_.file; }
    /// The 1-based line number of the fault.
    std::size_t line() const noexcept { return where_.line; }
    /// The 1-based character column of the offending field; 0 for the whole line.
    std::size_t column() const noexcept { return where_.column; }

private:
    static std::string format(const source_location& where, const std::string& what) {
        return "crushprob::io: " + where.file + ":" + std::to_string(where.line) + ":" +
               std::to_string(where.column) + ": " + what;
    }
    source_location where_;
};

/// Thrown when a file cannot be opened or read at all (the operating system's
/// reason is in the message).
class file_error : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

}  // namespace io
}  // namespace crushprob

#endif
