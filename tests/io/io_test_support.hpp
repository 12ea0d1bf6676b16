// Helpers shared by the io test programs.
#ifndef CRUSHPROB_TESTS_IO_SUPPORT_HPP
#define CRUSHPROB_TESTS_IO_SUPPORT_HPP

#include <crushprob/io/parse_error.hpp>

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

namespace io_test {

/// Path of a committed fixture.
inline std::string fixture(const std::string& name) {
    return std::string(CRUSHPROB_IO_TEST_DATA) + "/" + name;
}

/// Writes `text` to a fresh file in a temp folder of the running test (so
/// that tests run in parallel never share a file) and returns its path.
inline std::string write_temp(const std::string& name, const std::string& text) {
    const auto* test = ::testing::UnitTest::GetInstance()->current_test_info();
    const auto dir = std::filesystem::temp_directory_path() / "crushprob_io_tests" /
                     (std::string(test->test_suite_name()) + "." + test->name());
    std::filesystem::create_directories(dir);
    const auto path = (dir / name).string();
    std::ofstream out(path, std::ios::binary);
    out << text;
    return path;
}

/// Runs `action`, requires a parse_error at `line`:`column` whose message
/// contains `fragment` and the file name, the line and the column.
inline void expect_parse_error(const std::function<void()>& action, std::size_t line,
                               std::size_t column, const std::string& fragment) {
    try {
        action();
        ADD_FAILURE() << "no parse_error thrown (expected one at " << line << ":" << column << ")";
    } catch (const crushprob::io::parse_error& e) {
        EXPECT_EQ(e.line(), line) << e.what();
        EXPECT_EQ(e.column(), column) << e.what();
        const std::string message = e.what();
        EXPECT_NE(message.find(fragment), std::string::npos) << message;
        const std::string place =
            e.file() + ":" + std::to_string(line) + ":" + std::to_string(column) + ":";
        EXPECT_NE(message.find(place), std::string::npos) << message;
    }
}

}  // namespace io_test

#endif
