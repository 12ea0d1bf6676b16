// Every model and the composition compile and run for float types other than
// double: long double here (cpp_bin_float_50 is exercised by the reference tests).

#include <crushprob/crushprob.hpp>

#include <boost/multiprecision/cpp_bin_float.hpp>
#include <boost/multiprecision/cpp_dec_float.hpp>

#include <gtest/gtest.h>

#include <limits>

namespace {

// The 61-point Kronrod order is compiled only for the types whose tolerance floor
// (4ε, require_tolerance) lies below the 1e-20 where with_kronrod_order turns to it;
// a type left out wrongly would integrate its 50-digit references at 31 points.
template <class Real>
bool gate_leaves_out_only_types_that_cannot_reach_1e20() {
    return crushprob::detail::admits_tolerance_below_1e20<Real>() ||
           4 * std::numeric_limits<Real>::epsilon() >= Real(1e-20);
}

}  // namespace

static_assert(!crushprob::detail::admits_tolerance_below_1e20<double>());
static_assert(std::numeric_limits<long double>::digits > 64 ||
              !crushprob::detail::admits_tolerance_below_1e20<long double>());
static_assert(crushprob::detail::admits_tolerance_below_1e20<boost::multiprecision::cpp_bin_float_50>());
static_assert(crushprob::detail::admits_tolerance_below_1e20<boost::multiprecision::cpp_bin_float_quad>());
// A decimal type: its numeric_limits digits (50) count decimal places, not bits.
static_assert(crushprob::detail::admits_tolerance_below_1e20<boost::multiprecision::cpp_dec_float_50>());

TEST(RealTypes, OnlyTypesAdmittingToleranceBelow1e20CompileThe61PointOrder) {
    EXPECT_TRUE(gate_leaves_out_only_types_that_cannot_reach_1e20<float>());
    EXPECT_TRUE(gate_leaves_out_only_types_that_cannot_reach_1e20<double>());
    EXPECT_TRUE(gate_leaves_out_only_types_that_cannot_reach_1e20<long double>());
    EXPECT_TRUE(gate_leaves_out_only_types_that_cannot_reach_1e20<boost::multiprecision::cpp_bin_float_50>());
    EXPECT_TRUE(gate_leaves_out_only_types_that_cannot_reach_1e20<boost::multiprecision::cpp_dec_float_50>());
}

TEST(RealTypes, LongDoubleAgreesWithDoubleOnThePaperScenes) {
    using L = long double;
    // The paper's constants as long double literals (paper.hpp's default for L).
    const auto eq7 = crushprob::paper::eq7_scene<L>();
    const auto eq15 = crushprob::paper::eq15_scene<L>();
    const auto eq8 = crushprob::paper::eq8_scene<L>();
    // NOTES.md spot values at 40 N.
    EXPECT_NEAR(double(crush_probability(eq7, 40.0L).value / 1.99805781728314e-9L), 1.0, 1e-13);
    EXPECT_NEAR(double(crush_probability(eq15, 40.0L).value / 1.92693147653068e-7L), 1.0, 1e-13);
    EXPECT_NEAR(double(crush_probability(eq8, 40.0L).value / 5.9440861665464e-7L), 1.0, 1e-13);
}
