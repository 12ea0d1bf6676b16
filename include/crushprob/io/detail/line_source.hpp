#ifndef CRUSHPROB_IO_DETAIL_LINE_SOURCE_HPP
#define CRUSHPROB_IO_DETAIL_LINE_SOURCE_HPP

/// \file
/// Buffered line-by-line reading of a text file: the one place that touches
/// the file, so that every reader streams with memory bounded by the buffer.

#include <crushprob/io/parse_error.hpp>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace crushprob {
namespace io {
namespace detail {

/// Reads a file in large blocks and hands out one line at a time as a view
/// into the block (valid until the next call). Lines end in "\n" or "\r\n";
/// a last line without its newline is still returned.
class line_source {
public:
    /// Opens `path`; throws file_error when it cannot be opened.
    explicit line_source(std::string path, std::size_t block_bytes = std::size_t(1) << 20)
        : path_(std::move(path)), file_(std::fopen(path_.c_str(), "rb"), &std::fclose),
          buffer_(block_bytes) {
        if (!file_)
            throw file_error("crushprob::io: cannot open '" + path_ + "': " +
                             std::strerror(errno));
    }

    /// The next line without its terminator; false at the end of the file.
    bool next(std::string_view& line) {
        for (;;) {
            const char* start = buffer_.data() + begin_;
            const char* stop = buffer_.data() + end_;
            if (const void* newline = std::memchr(start, '\n', std::size_t(stop - start))) {
                const char* nl = static_cast<const char*>(newline);
                begin_ = std::size_t(nl + 1 - buffer_.data());
                line = trim_cr(std::string_view(start, std::size_t(nl - start)));
                ++line_number_;
                return true;
            }
            if (eof_) {
                if (begin_ == end_) return false;
                line = trim_cr(std::string_view(start, end_ - begin_));
                begin_ = end_;
                ++line_number_;
                return true;
            }
            refill();
        }
    }

    /// 1-based number of the line last returned by next().
    std::size_t line_number() const noexcept { return line_number_; }
    /// The path given to the constructor.
    const std::string& path() const noexcept { return path_; }

    /// Throws parse_error at the current line and the given 1-based column.
    [[noreturn]] void fail(std::size_t column, const std::string& what) const {
        throw parse_error(source_location{path_, line_number_, column}, what);
    }

private:
    static std::string_view trim_cr(std::string_view s) {
        if (!s.empty() && s.back() == '\r') s.remove_suffix(1);
        return s;
    }

    // Moves the unread tail to the front and fills the rest; grows the block
    // only when a single line is longer than it.
    void refill() {
        const std::size_t tail = end_ - begin_;
        if (begin_ > 0 && tail > 0) std::memmove(buffer_.data(), buffer_.data() + begin_, tail);
        begin_ = 0;
        end_ = tail;
        if (end_ == buffer_.size()) buffer_.resize(buffer_.size() * 2);
        const std::size_t got = std::fread(buffer_.data() + end_, 1, buffer_.size() - end_, file_.get());
        end_ += got;
        if (got == 0) {
            if (std::ferror(file_.get()))
                throw file_error("crushprob::io: error reading '" + path_ + "': " +
                                 std::strerror(errno));
            eof_ = true;
        }
    }

    std::string path_;
    std::unique_ptr<std::FILE, int (*)(std::FILE*)> file_;
    std::vector<char> buffer_;
    std::size_t begin_ = 0;
    std::size_t end_ = 0;
    std::size_t line_number_ = 0;
    bool eof_ = false;
};

}  // namespace detail
}  // namespace io
}  // namespace crushprob

#endif
