// Interpolated curves far from the paper's scenes (issue 4's honesty, issue 7's
// ranges): random Eq. 7-type scenes (Eq. 1 with an integer power b ≤ 63, any
// a, c and a normalising d, with a power-law strength) and Eq. 8-type ones (an
// exponential tail from f_min with a power law), over random spans of mean
// force from 1e-3 N to 1e7 N where ln P runs down to −1e6. Against their closed
// forms at 50 digits at points between the nodes: the estimate bounds the true
// error; it stays within the tolerance unless rounding of ln P dominates; and
// points whose evaluation leaves a model's domain carry the pointwise flags.

#include <crushprob/force/exponential_tail.hpp>
#include <crushprob/force/power_exponential.hpp>
#include <crushprob/interpolated_curve.hpp>
#include <crushprob/strength/power_law.hpp>

#include <crushprob_test_support.hpp>

#include "stress_support.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

using crushprob_stress::rng;
using crushprob_test::reference_real;

namespace {

constexpr double eps = std::numeric_limits<double>::epsilon();
const double tolerances[] = {1e-4, 1e-6, 1e-9, 1e-12};

/// A power law whose exponent is above −1, so that Eqs. 7 and 8 have closed forms.
crushprob_stress::power_law_params draw_closed_form_power_law(rng& g) {
    auto p = crushprob_stress::draw_power_law(g);
    p.exponent = g.uniform(-0.999, 1);
    return p;
}

struct tally {
    std::size_t points = 0, covered = 0, interpolated_points = 0;
    double worst_ratio = 0;
    std::string worst;
};

template <class Scene, class ReferenceScene>
void check_curve(const std::string& what, const Scene& scene, const ReferenceScene& reference, double lo, double hi, tally& t) {
    constexpr Eigen::Index points = 3000;
    const Eigen::ArrayXd fbars = Eigen::exp(Eigen::ArrayXd::LinSpaced(points, std::log(lo), std::log(hi)));
    for (double tol : tolerances) {
        const auto curve = crushprob::crush_probability_curve_interpolated(scene, fbars, crushprob_test::options(tol));
        for (Eigen::Index k = 5; k < points; k += 97) {
            const double f = fbars[k];
            const auto r = crush_probability(scene, f, crushprob_test::options(tol));
            char where[160];
            std::snprintf(where, sizeof where, " at F = %.17g N, tol %g", f, tol);
            ASSERT_EQ(curve.valid[static_cast<std::size_t>(k)], r.valid) << what << where;
            if (!r.valid) continue;
            crushprob::probability_result<double> point;
            point.value = curve.value[k];
            point.log_value = curve.log_value[k];
            point.rel_error = curve.rel_error[k];
            const reference_real truth_log =
                crush_probability(reference, reference_real(f), crushprob_test::options(reference_real("1e-30"))).log_value;
            const double truth = crushprob_test::true_error(point, truth_log);
            ++t.points;
            if (truth <= point.rel_error) ++t.covered;
            if (curve.log_value[k] != r.log_value) ++t.interpolated_points;
            if (truth / point.rel_error > t.worst_ratio) {
                t.worst_ratio = truth / point.rel_error;
                t.worst = what + where;
            }
            EXPECT_LE(truth, point.rel_error) << what << where << ", ln P = " << point.log_value;
            // Where rounding dominates: the nodes' floor, 64ε(1 + |ln P|), times the
            // Lebesgue constant (under 4), plus the rounding of ln F̄ times the slope
            // of ln P in it (about |ln P| |ln F̄| ε, bounded by Σ k²|c_k|, seen up to
            // 1.5 times the floor), plus the tolerance.
            const double largest_log = std::abs(curve.log_value.minCoeff());
            EXPECT_LE(point.rel_error, std::max(tol, 8 * 65 * eps * (1 + largest_log) + tol)) << what << where;
        }
    }
}

/// The force drawn, a closed-form power law and a span drawn after it: the curve checked.
template <class ForceParams>
void check_random_scene(const ForceParams& force, rng& g, tally& t) {
    using crushprob_stress::make;
    const auto strength = draw_closed_form_power_law(g);
    const double lo = g.log_uniform(1e-3, 1e4), hi = lo * g.log_uniform(3, 1e3);
    check_curve(crushprob_stress::describe(force) + " with " + crushprob_stress::describe(strength),
                crushprob::make_scene(make<double>(force), make<double>(strength)),
                crushprob::make_scene(make<reference_real>(force), make<reference_real>(strength)), lo, hi, t);
}

}  // namespace

TEST(InterpolatedCurves, RandomScenesOverWideSpansAreHonest) {
    rng g(20261220);
    tally t;
    const int scenes = crushprob_test::under_sanitizers ? 4 : 16;
    for (int n = 0; n < scenes; ++n) {
        auto force = crushprob_stress::draw_power_exponential(g);
        force.b = std::floor(g.uniform(0, 64));
        force.d = crushprob_stress::normalising_d(force);
        check_random_scene(force, g, t);
    }
    for (int n = 0; n < scenes; ++n) check_random_scene(crushprob_stress::draw_exponential_tail(g), g, t);
    std::printf("[stress] interpolated curves: estimate >= true error at %zu of %zu points (%zu interpolated); worst "
                "true/estimate %.3g at %s\n",
                t.covered, t.points, t.interpolated_points, t.worst_ratio, t.worst.c_str());
    EXPECT_GT(t.interpolated_points, t.points / 2);
}
