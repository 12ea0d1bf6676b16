// Quasi-static 1-D compression of a small sample: the two stress measures
// agree, and the normalised max-force pdf has the paper's shape at three
// stress levels.
#include "dem_test_support.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cmath>
#include <numeric>
#include <vector>

namespace dem = crushprob::dem;

namespace {

struct level {
    double target_stress = 0;
    double wall_stress = 0, love_weber_stress = 0, unbalanced = 0;
    std::vector<double> normalised_max_force;  // f = F / F_mean over the crush zone
};

/// Two-sample Kolmogorov–Smirnov statistic sup |F_a - F_b|.
double ks_statistic(std::vector<double> a, std::vector<double> b) {
    std::sort(a.begin(), a.end());
    std::sort(b.begin(), b.end());
    std::size_t i = 0, j = 0;
    double worst = 0;
    while (i < a.size() && j < b.size()) {
        const double x = std::min(a[i], b[j]);
        while (i < a.size() && a[i] <= x) ++i;
        while (j < b.size() && b[j] <= x) ++j;
        worst = std::max(worst, std::fabs(static_cast<double>(i) / a.size() - static_cast<double>(j) / b.size()));
    }
    return worst;
}

class Compression : public ::testing::Test {
protected:
    static std::vector<level> levels;

    static void SetUpTestSuite() {
        // 2000 spheres in a 38 mm wide box, friction 0.5 during growth: a
        // packing jammed at about 1.5 MPa. Compressed at 0.4 m/s total (strain
        // rate ~10/s, inertial number ~1e-3 at these stresses) with local
        // damping 0.7: quasi-static enough for the stress comparison.
        auto sim = dem_test::small_jammed_sample(2000, 0.038, 7, 1);
        sim->set_crushing(std::vector<double>(sim->size(), std::numeric_limits<double>::infinity()), 9e-3);
        sim->set_wall_velocity(dem::z_min, 0.2);
        sim->set_wall_velocity(dem::z_max, -0.2);
        for (double target : {3e6, 6e6, 9e6}) {
            while (sim->wall_stress_axial() < target && sim->steps_taken() < 400000) sim->run(100);
            level l;
            l.target_stress = target;
            l.unbalanced = sim->unbalanced_ratio();
            const double mean = sim->mean_max_force_active();
            for (std::size_t i = 0; i < sim->size(); ++i)
                if (sim->in_crush_zone(i)) l.normalised_max_force.push_back(sim->max_normal_force(i) / mean);
            // The two stresses agree for a packing in equilibrium; under
            // loading, inertia makes them differ from sample to sample, so
            // compare their averages over 20 samples (2000 steps, strain ~2e-3).
            constexpr int samples = 20;
            for (int k = 0; k < samples; ++k) {
                l.wall_stress += sim->wall_stress_axial() / samples;
                l.love_weber_stress += sim->love_weber_stress()[8] / samples;
                sim->run(100);
            }
            levels.push_back(l);
            double above_two = 0, excess1 = 0, tail1 = 0, excess2 = 0, tail2 = 0;
            for (double v : l.normalised_max_force) {
                above_two += v > 2;
                if (v > 1) excess1 += v - 1, ++tail1;
                if (v > 2) excess2 += v - 2, ++tail2;
            }
            std::printf("level %.3g Pa: step %lld wall %.6g LW %.6g unbalanced %.3g F_mean %.4g N active %zu "
                        "P(f>2) %.4f rate(f>1) %.3f rate(f>2) %.3f\n",
                        target, static_cast<long long>(sim->steps_taken()), l.wall_stress, l.love_weber_stress,
                        l.unbalanced, mean, l.normalised_max_force.size(),
                        above_two / l.normalised_max_force.size(), tail1 / excess1, tail2 / excess2);
        }
    }
};
std::vector<level> Compression::levels;

}  // namespace

// One test rather than four: ctest runs every test in its own process, so a
// suite-level fixture (the 2000-sphere compression, the slow part) would run
// once per test.
TEST_F(Compression, StressMeasuresAgreeAndTheMaxForcePdfHasAnExponentialTail) {
    ASSERT_EQ(levels.size(), 3u);
    // The three stress levels are reached.
    for (const level& l : levels) {
        // Averaged over the 2000 steps after the level was first reached.
        EXPECT_GT(l.wall_stress, l.target_stress);
        EXPECT_LT(l.wall_stress, 1.25 * l.target_stress);
        EXPECT_GT(l.normalised_max_force.size(), 600u);
    }
    // Wall stress and Love–Weber stress agree within 5 %.
    for (const level& l : levels) {
        EXPECT_NEAR(l.love_weber_stress, l.wall_stress, 0.05 * l.wall_stress) << "at " << l.target_stress << " Pa";
        EXPECT_LT(l.unbalanced, 0.05) << "the comparison assumes near-equilibrium";
    }
    // The normalised max-force pdf has a tail above f = 2 decaying exponentially.
    for (const level& l : levels) {
        const auto& f = l.normalised_max_force;
        const double n = static_cast<double>(f.size());
        const double above_two = static_cast<double>(std::count_if(f.begin(), f.end(), [](double v) { return v > 2; })) / n;
        // Paper: 0.0348 (Eq. 2), 0.0276 (normalised Eq. 1). This kernel on a
        // ~1000-particle zone gives 0.06 to 0.11 between 3 and 9 MPa (a broader
        // pdf than the paper's; docs/dem.md). Band: a real tail, neither a
        // narrow Gaussian (below 0.015) nor a heavy one (above 0.15).
        EXPECT_GT(above_two, 0.015) << "at " << l.target_stress << " Pa";
        EXPECT_LT(above_two, 0.15) << "at " << l.target_stress << " Pa";
        // Decay rate of the tail beyond f = 1 by maximum likelihood for a
        // shifted exponential: 1 / mean(f - 1). Paper's Eq. 2: 3.77 for f > 2.
        double excess = 0;
        std::size_t tail = 0;
        for (double v : f)
            if (v > 1) excess += v - 1, ++tail;
        ASSERT_GT(tail, 100u);
        const double rate = static_cast<double>(tail) / excess;
        // Band [1.2, 4.5]: from the decay of a maximum of ~5 exponentially
        // distributed contact forces (about 2.3 in units of its mean) to a
        // little above the paper's 3.77; measured here 1.4 to 1.9.
        EXPECT_GT(rate, 1.2) << "at " << l.target_stress << " Pa";
        EXPECT_LT(rate, 4.5) << "at " << l.target_stress << " Pa";
    }
    // The normalised pdfs at the three levels collapse.
    // Threshold 0.1: twice the 5 % critical value of independent samples of
    // ~1000 (1.36 sqrt(2/1000) = 0.061) would be 0.12; the three states are
    // one sample at three times, so they must do better than that.
    for (std::size_t a = 0; a < 3; ++a)
        for (std::size_t b = a + 1; b < 3; ++b)
            EXPECT_LT(ks_statistic(levels[a].normalised_max_force, levels[b].normalised_max_force), 0.1)
                << levels[a].target_stress << " Pa vs " << levels[b].target_stress << " Pa";
}
