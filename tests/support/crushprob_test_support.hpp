#ifndef CRUSHPROB_TEST_SUPPORT_HPP
#define CRUSHPROB_TEST_SUPPORT_HPP

// Shared helpers of the test suites: the 50-digit reference type, relative
// differences, true errors of P, and assertions on the messages of rejected input.

#include <crushprob/core/result.hpp>

#include <gtest/gtest.h>

#include <boost/multiprecision/cpp_bin_float.hpp>

#include <cmath>
#include <cstddef>
#include <functional>
#include <string>

#if defined(__SANITIZE_ADDRESS__)
#define CRUSHPROB_TEST_UNDER_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define CRUSHPROB_TEST_UNDER_ASAN 1
#endif
#endif
#ifndef CRUSHPROB_TEST_UNDER_ASAN
#define CRUSHPROB_TEST_UNDER_ASAN 0
#endif

namespace crushprob_test {

using reference_real = boost::multiprecision::cpp_bin_float_50;

/// Whether the test runs under AddressSanitizer (the asan preset: ASan + UBSan).
inline constexpr bool under_sanitizers = CRUSHPROB_TEST_UNDER_ASAN != 0;

/// Whether the k-th case of a loop runs: every case in the release tree, every
/// fourth under the sanitizers. For the loops whose cost is 50-digit arithmetic
/// (references, or the 50-digit model itself), which the sanitizers slow several
/// times over (docs/reliability.md, *CI stage times*): under them the code under
/// test still runs on a spread of cases, and the release stage runs them all.
/// The caller draws the k-th case's random parameters before asking, so that the
/// cases that run are the same ones in both trees.
inline bool in_sanitizer_sample(std::size_t k) { return !under_sanitizers || k % 4 == 0; }

inline double relative_difference(double value, const reference_real& reference) {
    const double ref = static_cast<double>(reference);
    if (ref == 0) return std::abs(value);
    return std::abs(static_cast<double>((reference_real(value) - reference) / reference));
}

/// |a − b| / max(1, |b|): the error measure for logarithms, absolute near zero.
inline double log_difference(double value, const reference_real& reference) {
    const double ref = static_cast<double>(reference);
    const double scale = std::abs(ref) > 1 ? std::abs(ref) : 1.0;
    return std::abs(static_cast<double>(reference_real(value) - reference)) / scale;
}

/// Evaluation options that ask for `tolerance`.
template <class Real>
crushprob::evaluation_options<Real> options(const Real& tolerance) {
    crushprob::evaluation_options<Real> o;
    o.relative_tolerance = tolerance;
    return o;
}

/// The true relative error of P: |ln P − ln P_ref| is P's relative error to first
/// order, and stays meaningful where P underflows (below 1e-300).
inline double true_error(const crushprob::probability_result<double>& r, const reference_real& log_reference) {
    using std::abs;
    const reference_real d = abs(reference_real(r.log_value) - log_reference);
    return static_cast<double>(d < 1e-3 ? reference_real(abs(expm1(d))) : d);
}

/// Expects `action` to throw E whose message contains every fragment.
template <class E = std::invalid_argument>
::testing::AssertionResult throws_naming(const std::function<void()>& action,
                                          std::initializer_list<std::string> fragments) {
    try {
        action();
    } catch (const E& error) {
        const std::string message = error.what();
        for (const auto& fragment : fragments)
            if (message.find(fragment) == std::string::npos)
                return ::testing::AssertionFailure() << "message \"" << message << "\" lacks \"" << fragment << "\"";
        return ::testing::AssertionSuccess();
    } catch (const std::exception& other) {
        return ::testing::AssertionFailure() << "threw the wrong type: " << other.what();
    }
    return ::testing::AssertionFailure() << "did not throw";
}

}  // namespace crushprob_test

#endif
