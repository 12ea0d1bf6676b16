// The paper's cross-check (Marketos & Bolton 2007, Section 4): the crushed
// fraction of a crushing run against the library's P(F̄), computed from the
// same kernel's no-crush max-force pdf and the strength model the run draws
// from, agrees at low F̄, before crushing events interact.
#include "dem_test_support.hpp"

#include "dem/strength_draw.hpp"

#include <crushprob/force/tabulated.hpp>
#include <crushprob/probability.hpp>
#include <crushprob/strength/power_law.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

namespace dem = crushprob::dem;

namespace {

constexpr double margin = 9e-3;             // 3 mean diameters, as in the paper
constexpr double half_rate = 0.2;           // m/s per wall, as in the Compression test
constexpr std::int64_t warm_up_steps = 1000;  // shared by both runs, see below
constexpr std::int64_t series_every = 500;  // steps between series points
constexpr std::int64_t max_series_points = 60;
// "Low F̄": the points where the predicted crushed fraction is below 2 %
// (nP up to ~22 on this zone of ~1090 active grains). There the band
// (about +-14 at nP = 20) no longer admits a run without crushes, so a
// run whose strengths are twice Eq. 3's (1 crush by then) fails it; so
// does one with half Eq. 3's (55 crushes at once, a collapse). Both were
// checked by editing the draw below; the x 2 model at the end checks the
// same power on every run.
constexpr double low_p_bound = 0.02;

struct series_point {
    double mean_force = 0;  // F_mean_max of the crushing run [N]
    double crushed = 0;     // cumulative crushes
};

struct agreement {
    int checked = 0, outside = 0;
    double largest_expected = 0;  // largest nP among the checked points
};

/// The binomial criterion: at every series point with P < low_p_bound,
/// |k - nP| <= 3 sqrt(nP(1 - P)) + 1, n the active particles at the start.
template <class Scene>
agreement compare(const Scene& scene, const std::vector<series_point>& series, double n, const char* label) {
    agreement out;
    for (const series_point& s : series) {
        const auto r = crushprob::crush_probability(scene, s.mean_force);
        EXPECT_TRUE(r.valid) << label << " at F = " << s.mean_force;
        const double p = r.value;
        if (!(p < low_p_bound)) continue;
        const double expected = n * p;
        const double band = 3 * std::sqrt(expected * (1 - p)) + 1;
        ++out.checked;
        out.largest_expected = std::max(out.largest_expected, expected);
        const bool inside = std::fabs(s.crushed - expected) <= band;
        out.outside += inside ? 0 : 1;
        std::printf("%s: F_mean_max %7.3f N  crushed %3.0f  nP %7.3f  band %6.3f%s\n", label, s.mean_force,
                    s.crushed, expected, band, inside ? "" : "  OUTSIDE");
    }
    return out;
}

void compress(dem::simulation& sim) {
    sim.set_wall_velocity(dem::z_min, half_rate);
    sim.set_wall_velocity(dem::z_max, -half_rate);
}

}  // namespace

TEST(CrushProbability, CrushedFractionAgreesWithTheLibrarysPredictionAtLowMeanForce) {
    // The Compression test's sample (2000 spheres, 38 mm box, jammed at a few
    // MPa by preparation). A shared warm-up under compression first, so that
    // neither run starts with the prepared state's unbalanced forces: the
    // largest forces relax by ~10 % in the first hundred steps, which would
    // crush grains that loading never brings to their strength.
    auto sample = dem_test::small_jammed_sample(2000, 0.038, 7, 1);
    const std::size_t n = sample->size();
    sample->set_crushing(std::vector<double>(n, std::numeric_limits<double>::infinity()), margin);
    compress(*sample);
    sample->run(warm_up_steps);

    // 1. No crushing: normalised max forces of the active particles at three
    //    stress levels, pooled (their pdfs collapse: Compression test), into
    //    the library's empirical force model.
    dem::simulation nocrush = *sample;
    std::vector<double> pooled;
    for (double level : {3.5e6, 4.5e6, 5.5e6}) {
        while (nocrush.wall_stress_axial() < level && nocrush.steps_taken() < 200000) nocrush.run(100);
        const double mean = nocrush.mean_max_force_active();
        for (std::size_t i = 0; i < nocrush.size(); ++i)
            if (nocrush.in_crush_zone(i)) pooled.push_back(nocrush.max_normal_force(i) / mean);
    }
    ASSERT_GE(nocrush.wall_stress_axial(), 5.5e6);
    const auto force = crushprob::tabulated_force<double>::from_samples(pooled, 50, 0.05);

    // 2. Crushing, same state and loading, strengths drawn from Eq. 3.
    const crushprob::power_law_strength<double> eq3(0.0395, -0.5, 160, 640);
    dem::simulation crushing = *sample;
    std::vector<double> radius_by_id(n);
    for (std::size_t i = 0; i < n; ++i) radius_by_id.at(static_cast<std::size_t>(crushing.id(i))) = crushing.radius(i);
    const auto strengths = dem::draw_strengths([&](double, double u) { return eq3.quantile(u); }, radius_by_id, 7);
    crushing.set_crushing(strengths, margin);
    const double active0 = static_cast<double>(crushing.active_count());
    std::printf("active particles at the start: %g\n", active0);
    ASSERT_GT(active0, 800.0);
    std::vector<series_point> series;
    const auto prediction = crushprob::make_scene(force, eq3.normalised());
    for (std::int64_t k = 0; k < max_series_points; ++k) {
        crushing.run(series_every);
        series.push_back({crushing.mean_max_force_active(), static_cast<double>(crushing.crushed_count())});
        if (!(crushprob::crush_probability(prediction, series.back().mean_force).value < low_p_bound)) break;
    }

    const agreement eq3_check = compare(prediction, series, active0, "Eq. 3");
    EXPECT_EQ(eq3_check.outside, 0) << "of " << eq3_check.checked << " points with P < " << low_p_bound;
    // The check has power: enough points, reaching an nP where the band
    // excludes zero crushes (nP > 3 sqrt(nP) + 1 from nP ~ 13 on).
    EXPECT_GE(eq3_check.checked, 15);
    EXPECT_GT(eq3_check.largest_expected, 15.0);
    EXPECT_GT(series.back().crushed, 5.0);

    // The same criterion rejects a strength model off by a factor of 2 (Eq. 3
    // on [320, 1280] N): the test can fail.
    const crushprob::power_law_strength<double> doubled(0.0395 / std::sqrt(2.0), -0.5, 320, 1280);
    const agreement doubled_check = compare(crushprob::make_scene(force, doubled.normalised()), series, active0,
                                            "Eq. 3 x 2");
    EXPECT_GT(doubled_check.outside, doubled_check.checked / 2);
}
