// Histograms of f = F/F̄: edges, counts, densities, Poisson errors, tail merging,
// the (f, I_R) grid, and rejected input.

#include <crushprob/fit/histogram.hpp>

#include <crushprob_test_support.hpp>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

using crushprob_test::throws_naming;

namespace {

std::vector<double> exponential_forces(std::size_t count, double mean_force, std::uint64_t seed) {
    std::mt19937_64 engine(seed);
    std::exponential_distribution<double> draw(1 / mean_force);
    std::vector<double> forces(count);
    for (double& f : forces) f = draw(engine);
    return forces;
}

}  // namespace

TEST(ForceHistogram, NormalisesBySampleMeanAndCountsEverySample) {
    const auto forces = exponential_forces(5000, 40.0, 1);
    const auto h = crushprob::make_force_histogram(forces);
    double sum = 0;
    for (double f : forces) sum += f;
    EXPECT_NEAR(h.mean_force, sum / 5000, 1e-9);
    std::size_t total = 0;
    double mass = 0;
    for (const auto& bin : h.bins) {
        total += bin.count;
        mass += bin.density * bin.width;
        EXPECT_NEAR(bin.standard_error, std::sqrt(double(bin.count)) / (5000 * bin.width), 1e-15);
        EXPECT_NEAR(bin.width, bin.upper - bin.lower, 1e-15);
    }
    EXPECT_EQ(total, 5000u);
    EXPECT_NEAR(mass, 1.0, 1e-12);
    EXPECT_EQ(h.edges.size(), h.bins.size() + 1);
}

TEST(ForceHistogram, LinearBodyThenLogSpacedTailWithEnoughCounts) {
    const auto forces = exponential_forces(5000, 1.0, 2);
    crushprob::histogram_options options;
    options.normalising_force = 1;
    options.body_bins = 10;
    options.tail_start = 1.5;
    options.tail_bins = 15;
    options.min_tail_count = 10;
    const auto h = crushprob::make_force_histogram(forces, options);
    ASSERT_EQ(h.first_tail_bin, 10u);
    for (std::size_t k = 0; k < 10; ++k) EXPECT_NEAR(h.bins[k].width, 0.15, 1e-12);
    EXPECT_NEAR(h.edges[10], 1.5, 1e-15);
    EXPECT_NEAR(h.edges.back(), *std::max_element(h.samples.begin(), h.samples.end()), 1e-15);
    // The tail edges are a subset of a geometric grid: log widths are multiples of one step.
    const double step = std::log(h.edges.back() / 1.5) / 15;
    for (std::size_t k = h.first_tail_bin; k < h.bins.size(); ++k) {
        const double steps = std::log(h.bins[k].upper / h.bins[k].lower) / step;
        EXPECT_NEAR(steps, std::round(steps), 1e-6);
        EXPECT_GE(h.bins[k].count, 10u);
        EXPECT_NEAR(h.bins[k].centre, std::sqrt(h.bins[k].lower * h.bins[k].upper), 1e-12);
    }
}

TEST(ForceHistogram, JointGridCountsCellsAndNormalisesAsJointDensity) {
    const auto forces = exponential_forces(4000, 1.0, 3);
    std::mt19937_64 engine(4);
    std::uniform_real_distribution<double> radius(1e-3, 2e-3);
    std::vector<double> radii(forces.size());
    for (double& r : radii) r = radius(engine);
    crushprob::histogram_options options;
    options.radius_bins = 4;
    options.radius_min = 1e-3;
    options.radius_max = 2e-3;
    const auto h = crushprob::make_force_radius_histogram(forces, radii, options);
    ASSERT_EQ(h.rows(), 4u);
    ASSERT_EQ(h.cells.size(), h.rows() * h.columns());
    std::size_t total = 0;
    double mass = 0;
    for (const auto& cell : h.cells) {
        total += cell.force_bin.count;
        mass += cell.force_bin.density * cell.force_bin.width * (cell.index_upper - cell.index_lower);
    }
    EXPECT_EQ(total, forces.size());
    EXPECT_NEAR(mass, 1.0, 1e-12);
    EXPECT_NEAR(h.radius_indices[0], (radii[0] - 1e-3) / 1e-3, 1e-12);
    EXPECT_DOUBLE_EQ(h.cell(3, 0).index_upper, 1.0);
}

TEST(ForceHistogram, RejectsBadSamplesAndOptionsByName) {
    using crushprob::make_force_histogram;
    const double nan = std::numeric_limits<double>::quiet_NaN();
    EXPECT_TRUE(throws_naming<crushprob::invalid_parameter>([] { make_force_histogram({}); }, {"max_forces", "0"}));
    EXPECT_TRUE(throws_naming<crushprob::invalid_parameter>([] { make_force_histogram({1.0}); }, {"max_forces", "at least 2"}));
    EXPECT_TRUE(throws_naming<crushprob::invalid_parameter>([&] { make_force_histogram({1.0, nan, 2.0}); },
                                                            {"max_forces", "sample 1", "nan"}));
    EXPECT_TRUE(throws_naming<crushprob::invalid_parameter>([] { make_force_histogram({1.0, -2.5}); },
                                                            {"max_forces", "-2.5"}));
    EXPECT_TRUE(throws_naming<crushprob::invalid_parameter>([] { make_force_histogram({0.0, 0.0}); }, {"max_forces", "zero"}));
    crushprob::histogram_options no_bins;
    no_bins.body_bins = 0;
    EXPECT_TRUE(throws_naming<crushprob::invalid_parameter>([&] { make_force_histogram({1.0, 2.0}, no_bins); },
                                                            {"body_bins", "0"}));
    crushprob::histogram_options bad_tail;
    bad_tail.tail_start = -1;
    EXPECT_TRUE(throws_naming<crushprob::invalid_parameter>([&] { make_force_histogram({1.0, 2.0}, bad_tail); },
                                                            {"tail_start", "-1"}));
    crushprob::histogram_options no_rows;
    no_rows.radius_bins = 0;
    EXPECT_TRUE(throws_naming<crushprob::invalid_parameter>(
        [&] { crushprob::make_force_radius_histogram({1.0, 2.0}, {1e-3, 2e-3}, no_rows); }, {"radius_bins", "0"}));
    EXPECT_TRUE(throws_naming<crushprob::invalid_parameter>(
        [&] { crushprob::make_force_radius_histogram({1.0, 2.0}, {1e-3}); }, {"radii", "1"}));
    EXPECT_TRUE(throws_naming<crushprob::invalid_parameter>(
        [&] { crushprob::make_force_radius_histogram({1.0, 2.0}, {1e-3, -2e-3}); }, {"radii", "-0.002"}));
    crushprob::histogram_options range;
    range.radius_min = 1e-3;
    range.radius_max = 1.5e-3;
    EXPECT_TRUE(throws_naming<crushprob::invalid_parameter>(
        [&] { crushprob::make_force_radius_histogram({1.0, 2.0}, {1e-3, 2e-3}, range); }, {"radii", "0.002"}));
}
