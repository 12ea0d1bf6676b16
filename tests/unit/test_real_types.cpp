// Every model and the composition compile and run for float types other than
// double: long double here (cpp_bin_float_50 is exercised by the reference tests).

#include <crushprob/crushprob.hpp>

#include <gtest/gtest.h>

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
