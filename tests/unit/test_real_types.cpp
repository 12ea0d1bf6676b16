// Every model and the composition compile and run for float types other than
// double: long double here (cpp_bin_float_50 is exercised by the reference tests).

#include <crushprob/crushprob.hpp>

#include <gtest/gtest.h>

TEST(RealTypes, LongDoubleAgreesWithDoubleOnThePaperScenes) {
    using L = long double;
    const auto eq7 = crushprob::make_scene(crushprob::power_exponential_force<L>(2.6L, 53, 15, 54),
                                           crushprob::power_law_strength<L>(0.0395L, -0.5L, 160, 640));
    const auto eq15 = crushprob::make_scene(crushprob::two_regime_force<L>(0.74L, 0.40L, 0.34L, 20.3L, -4.67L, -41.6L, 0.9L),
                                            crushprob::characteristic_stress_strength<L>(40e6L),
                                            crushprob::uniform_radius<L>(1e-3L, 2e-3L));
    const auto eq8 = crushprob::make_scene(crushprob::exponential_tail_force<L>(247, 3.77L, 2),
                                           crushprob::power_law_strength<L>(0.0395L, -0.5L, 160, 640));
    // NOTES.md spot values at 40 N.
    EXPECT_NEAR(double(crush_probability(eq7, 40.0L).value / 1.99805781728314e-9L), 1.0, 1e-13);
    EXPECT_NEAR(double(crush_probability(eq15, 40.0L).value / 1.92693147653068e-7L), 1.0, 1e-13);
    EXPECT_NEAR(double(crush_probability(eq8, 40.0L).value / 5.9440861665464e-7L), 1.0, 1e-13);
}
