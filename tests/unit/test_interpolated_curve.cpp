// Interpolated curves (interpolated_curve.hpp) and the Chebyshev series under
// them (core/chebyshev_series.hpp): the series interpolates and bounds as its
// theory says; an interpolated curve's estimate bounds its true error against
// 50 digits at points between the nodes, for every paper scene and the user
// callables, at every tolerance; points a panel would not repay (few points,
// a model's domain left, tolerances below 32ε) are those of the pointwise curve;
// and the order of the points and bad input behave.

#include <crushprob/core/chebyshev_series.hpp>
#include <crushprob/force/callable.hpp>
#include <crushprob/interpolated_curve.hpp>
#include <crushprob/paper.hpp>
#include <crushprob/strength/callable.hpp>
#include <crushprob/strength/weibull_characteristic_stress.hpp>

#include <crushprob_allocation_counter.hpp>
#include <crushprob_test_support.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <vector>

using crushprob_test::reference_real;

namespace {

using crushprob::paper::as_double;
template <class Real>
auto eq7() { return crushprob::paper::eq7_scene<Real, as_double>(); }
template <class Real>
auto eq8() { return crushprob::paper::eq8_scene<Real, as_double>(); }
template <class Real>
auto eq15() { return crushprob::paper::eq15_scene<Real, as_double>(); }
template <class Real>
auto eq13() {
    return crushprob::make_scene(crushprob::paper::eq11_force<Real, as_double>(),
                                 crushprob::weibull_characteristic_stress_strength<Real>(Real(3), Real(40e6), Real(1.5e-3)),
                                 crushprob::paper::dem_radii<Real, as_double>());
}
auto callables() {
    auto force = crushprob::make_callable_force<double>([](double f) { return std::exp(53 * std::log(f + 2.6) - 15 * f - 54); });
    auto strength = crushprob::make_callable_strength<double>([](double phi) { return 0.0395 / std::sqrt(phi); },
                                                              [](double phi) { return 0.079 * (std::sqrt(phi) - std::sqrt(160.0)); },
                                                              160.0, 640.0);
    return crushprob::make_scene(force, strength);
}

const double tolerances[] = {1e-4, 1e-6, 1e-9, 1e-12};
constexpr double eps = std::numeric_limits<double>::epsilon();

using crushprob_test::options;

crushprob::probability_result<double> point_of(const crushprob::probability_curve<double>& curve, Eigen::Index k) {
    crushprob::probability_result<double> r;
    r.value = curve.value[k];
    r.log_value = curve.log_value[k];
    r.abs_error = curve.abs_error[k];
    r.rel_error = curve.rel_error[k];
    r.valid = curve.valid[static_cast<std::size_t>(k)];
    return r;
}

/// A curve of `points` F̄ from 10 N to `last`, at every tolerance, checked against
/// 50 digits at `checked` of its points, spread over it so that they fall
/// anywhere between the nodes: the true error within the estimate, the estimate
/// within the tolerance unless rounding of ln P dominates it (the nodes' floor
/// 64ε(1 + |ln P|) times the Lebesgue constant, under 4), and the curve far
/// cheaper than its points one by one.
template <class Scene, class Reference>
void expect_honest_curve(const Scene& scene, Reference&& log_reference, double last, Eigen::Index points, int checked) {
    const Eigen::ArrayXd fbars = Eigen::ArrayXd::LinSpaced(points, 10, last);
    std::vector<Eigen::Index> at;
    // A prime stride: the checked points fall at unrelated places of the panels.
    for (Eigen::Index k = 0; k < points && int(at.size()) < checked; k += points / checked + 7) at.push_back(k);
    std::vector<reference_real> references;
    for (Eigen::Index k : at) references.push_back(log_reference(fbars[k]));
    for (double tol : tolerances) {
        const auto curve = crushprob::crush_probability_curve_interpolated(scene, fbars, options(tol));
        const double largest_log = std::abs(curve.log_value.minCoeff());
        const double estimate_cap = std::max(tol, 4 * 65 * eps * (1 + largest_log) + tol);
        double spent = 0;
        for (std::size_t e : curve.evaluations) spent += double(e);
        double sampled = 0;
        int samples = 0;
        for (Eigen::Index k = 0; k < points; k += points / 50, ++samples)
            sampled += double(crush_probability(scene, fbars[k], options(tol)).evaluations);
        const double one_by_one = sampled / samples * double(points);
        EXPECT_LT(spent, one_by_one / 10) << "tol = " << tol << ": the curve was not interpolated";
        for (std::size_t i = 0; i < at.size(); ++i) {
            const auto r = point_of(curve, at[i]);
            const double truth = crushprob_test::true_error(r, references[i]);
            EXPECT_LE(truth, r.rel_error) << "F = " << fbars[at[i]] << ", tol = " << tol << ", ln P = " << r.log_value;
            EXPECT_LE(r.rel_error, estimate_cap) << "F = " << fbars[at[i]] << ", tol = " << tol;
            EXPECT_TRUE(r.valid) << "F = " << fbars[at[i]];
        }
    }
}

/// ln P of Eqs. 7 and 8 by their closed forms at 50 digits (where a closed form
/// declines, the generic composition at 1e-30).
template <class ReferenceScene>
reference_real closed_form(const ReferenceScene& scene, const reference_real& f) {
    return crush_probability(scene, f, options(reference_real("1e-30"))).log_value;
}

template <class ReferenceScene>
auto generic_reference(const ReferenceScene& scene, const char* tolerance) {
    return [scene, tolerance](double f) {
        return crushprob::detail::crush_probability_generic(scene, reference_real(f), reference_real(tolerance)).log_value;
    };
}

}  // namespace

TEST(ChebyshevSeries, InterpolantOfAPolynomialIsItsSeries) {
    // p = 3 − T_1 + 0.5 T_4 − 0.25 T_7 at the 9 Lobatto points of degree 8.
    const std::vector<double> c{3, -1, 0, 0, 0.5, 0, 0, -0.25, 0};
    std::vector<double> values;
    for (std::size_t j = 0; j <= 8; ++j) {
        const double t = crushprob::chebyshev_lobatto_point<double>(j, 8);
        values.push_back(3 - t + 0.5 * std::cos(4 * std::acos(t)) - 0.25 * std::cos(7 * std::acos(t)));
    }
    const auto series = crushprob::chebyshev_series<double>::interpolant(values);
    ASSERT_EQ(series.degree(), 8u);
    for (std::size_t k = 0; k <= 8; ++k) EXPECT_NEAR(series.coefficients()[k], c[k], 8 * eps) << "k = " << k;
    for (double t = -1; t <= 1; t += 0.0625)
        EXPECT_NEAR(series(t), 3 - t + 0.5 * std::cos(4 * std::acos(t)) - 0.25 * std::cos(7 * std::acos(t)), 16 * eps) << t;
    EXPECT_EQ(crushprob::chebyshev_lobatto_point<double>(0, 8), 1.0);
    EXPECT_EQ(crushprob::chebyshev_lobatto_point<double>(8, 8), -1.0);
    EXPECT_EQ(crushprob::chebyshev_lobatto_point<double>(4, 8), 0.0);
}

TEST(ChebyshevSeries, UpperHalfBoundsTheErrorOfAnEntireFunctionAndTruncationKeepsItsBudget) {
    auto f = [](double t) { return std::exp(2 * t) * std::sin(3 * t + 0.5); };
    for (std::size_t n : {8u, 16u, 32u}) {
        std::vector<double> values;
        for (std::size_t j = 0; j <= n; ++j) values.push_back(f(crushprob::chebyshev_lobatto_point<double>(j, n)));
        auto series = crushprob::chebyshev_series<double>::interpolant(values);
        const double upper_half = series.tail_sum(n / 2);
        double worst = 0;
        for (int i = 0; i <= 2000; ++i) {
            const double t = -1 + i / 1000.0;
            worst = std::max(worst, std::abs(series(t) - f(t)));
        }
        EXPECT_LE(worst, std::max(upper_half, 64 * eps)) << "n = " << n;
        auto truncated = series;
        const double dropped = truncated.truncate(upper_half);
        EXPECT_LE(dropped, upper_half);
        double moved = 0;
        for (int i = 0; i <= 2000; ++i) moved = std::max(moved, std::abs(truncated(-1 + i / 1000.0) - series(-1 + i / 1000.0)));
        EXPECT_LE(moved, dropped + 16 * eps) << "n = " << n;
    }
}

TEST(ChebyshevSeries, ErrorsOfTheValuesSpreadByAtMostTheLebesgueBound) {
    std::mt19937_64 random(7);
    std::uniform_real_distribution<double> unit(-1, 1);
    for (std::size_t n : {16u, 32u, 64u}) {
        const double lebesgue = crushprob::chebyshev_lebesgue_bound<double>(n);
        EXPECT_LT(lebesgue, 3.7) << n;
        for (int trial = 0; trial < 20; ++trial) {
            // Errors of ±1 at the values, the signs of the worst case at some t among them.
            std::vector<double> errors;
            for (std::size_t j = 0; j <= n; ++j) errors.push_back(trial == 0 ? (j % 2 ? -1.0 : 1.0) : (unit(random) < 0 ? -1.0 : 1.0));
            const auto series = crushprob::chebyshev_series<double>::interpolant(errors);
            for (int i = 0; i <= 4000; ++i) EXPECT_LE(std::abs(series(-1 + i / 2000.0)), lebesgue) << "n = " << n;
        }
    }
}

TEST(InterpolatedCurve, Eq7EstimateBoundsTheTrueErrorBetweenNodes) {
    // Eq. 7's closed form at 50 digits: independent of the interpolation.
    const auto reference = eq7<reference_real>();
    expect_honest_curve(eq7<double>(), [&](double f) { return closed_form(reference, f); }, 300,
                        20000, crushprob_test::under_sanitizers ? 15 : 60);
}

TEST(InterpolatedCurve, UserCallablesEstimateBoundsTheTrueErrorBetweenNodes) {
    const auto reference = eq7<reference_real>();
    expect_honest_curve(callables(), [&](double f) { return closed_form(reference, f); }, 300,
                        20000, crushprob_test::under_sanitizers ? 15 : 60);
}

TEST(InterpolatedCurve, Eq8EstimateBoundsTheTrueErrorBetweenNodes) {
    const auto reference = eq8<reference_real>();
    expect_honest_curve(eq8<double>(), [&](double f) { return closed_form(reference, f); }, 80,
                        20000, crushprob_test::under_sanitizers ? 15 : 60);
}

TEST(InterpolatedCurve, Eq15EstimateBoundsTheTrueErrorBetweenNodes) {
    expect_honest_curve(eq15<double>(), generic_reference(eq15<reference_real>(), "1e-30"), 300, 20000,
                        crushprob_test::under_sanitizers ? 4 : 16);
}

TEST(InterpolatedCurve, Eq13EstimateBoundsTheTrueErrorBetweenNodes) {
    expect_honest_curve(eq13<double>(), generic_reference(eq13<reference_real>(), "1e-18"), 300, 4000,
                        crushprob_test::under_sanitizers ? 1 : 4);
}

TEST(InterpolatedCurve, FewPointsAreThePointwiseCurve) {
    const Eigen::ArrayXd fbars = Eigen::ArrayXd::LinSpaced(33, 10, 300);
    const auto interpolated = crushprob::crush_probability_curve_interpolated(eq15<double>(), fbars, options(1e-9));
    const auto pointwise = crushprob::crush_probability_curve(eq15<double>(), fbars, options(1e-9));
    for (Eigen::Index k = 0; k < fbars.size(); ++k) {
        EXPECT_EQ(interpolated.log_value[k], pointwise.log_value[k]);
        EXPECT_EQ(interpolated.abs_error[k], pointwise.abs_error[k]);
        EXPECT_EQ(interpolated.evaluations[static_cast<std::size_t>(k)], pointwise.evaluations[static_cast<std::size_t>(k)]);
    }
}

TEST(InterpolatedCurve, TolerancesBelow32EpsilonArePointwise) {
    const Eigen::ArrayXd fbars = Eigen::ArrayXd::LinSpaced(200, 10, 80);
    const auto interpolated = crushprob::crush_probability_curve_interpolated(eq8<double>(), fbars, options(16 * eps));
    const auto pointwise = crushprob::crush_probability_curve(eq8<double>(), fbars, options(16 * eps));
    for (Eigen::Index k = 0; k < fbars.size(); ++k) EXPECT_EQ(interpolated.log_value[k], pointwise.log_value[k]);
}

TEST(InterpolatedCurve, PointsOutsideADomainAreTakenOneByOneWithTheirFlags) {
    // Eq. 8's tail leaves its domain above 80 N: the nodes there are invalid, so
    // those points come from crush_probability, flags included.
    const Eigen::ArrayXd fbars = Eigen::ArrayXd::LinSpaced(3000, 10, 300);
    const auto interpolated = crushprob::crush_probability_curve_interpolated(eq8<double>(), fbars, options(1e-9));
    std::size_t spent = 0;
    for (Eigen::Index k = 0; k < fbars.size(); ++k) {
        const auto r = crush_probability(eq8<double>(), fbars[k], options(1e-9));
        EXPECT_EQ(interpolated.valid[static_cast<std::size_t>(k)], r.valid) << fbars[k];
        EXPECT_LE(std::abs(interpolated.log_value[k] - r.log_value), std::max(interpolated.rel_error[k], 1e-9))
            << fbars[k];
        if (!r.valid) {
            EXPECT_EQ(interpolated.log_value[k], r.log_value) << fbars[k];
        }
        spent += interpolated.evaluations[static_cast<std::size_t>(k)];
    }
    EXPECT_GT(std::count(interpolated.valid.begin(), interpolated.valid.end(), false), 2000);
    EXPECT_LT(spent, std::size_t(3000 * 2));
}

TEST(InterpolatedCurve, TheOrderOfThePointsDoesNotChangeThem) {
    Eigen::ArrayXd sorted = Eigen::ArrayXd::LinSpaced(5000, 10, 300);
    std::vector<Eigen::Index> permutation(5000);
    std::iota(permutation.begin(), permutation.end(), Eigen::Index(0));
    std::shuffle(permutation.begin(), permutation.end(), std::mt19937_64(3));
    Eigen::ArrayXd shuffled(5000);
    for (Eigen::Index k = 0; k < 5000; ++k) shuffled[k] = sorted[permutation[static_cast<std::size_t>(k)]];
    const auto a = crushprob::crush_probability_curve_interpolated(eq7<double>(), sorted, options(1e-9));
    const auto b = crushprob::crush_probability_curve_interpolated(eq7<double>(), shuffled, options(1e-9));
    for (Eigen::Index k = 0; k < 5000; ++k) {
        EXPECT_EQ(b.log_value[k], a.log_value[permutation[static_cast<std::size_t>(k)]]);
        EXPECT_EQ(b.mean_force[k], shuffled[k]);
    }
}

TEST(InterpolatedCurve, BadPointsAndTolerancesAreNamedBeforeAnyEvaluation) {
    Eigen::ArrayXd fbars = Eigen::ArrayXd::LinSpaced(100, 10, 300);
    fbars[5] = std::nan("");
    EXPECT_TRUE(crushprob_test::throws_naming([&] { crushprob::crush_probability_curve_interpolated(eq7<double>(), fbars); },
                                              {"mean_forces[5]", "nan", "positive and finite"}));
    fbars[5] = -1;
    EXPECT_TRUE(crushprob_test::throws_naming([&] { crushprob::crush_probability_curve_interpolated(eq7<double>(), fbars); },
                                              {"mean_forces[5]", "-1"}));
    fbars[5] = 20;
    EXPECT_TRUE(crushprob_test::throws_naming(
        [&] { crushprob::crush_probability_curve_interpolated(eq7<double>(), fbars, options(0.0)); }, {"relative_tolerance"}));
    const Eigen::ArrayXd none(0);
    EXPECT_EQ(crushprob::crush_probability_curve_interpolated(eq7<double>(), none).value.size(), 0);
}

TEST(InterpolatedCurve, LongDoubleCurvesInterpolateToo) {
    using ArrayL = Eigen::Array<long double, Eigen::Dynamic, 1>;
    const ArrayL fbars = ArrayL::LinSpaced(3000, 10, 300);
    const auto curve = crushprob::crush_probability_curve_interpolated(eq7<long double>(), fbars, options<long double>(1e-15L));
    const auto pointwise = crushprob::crush_probability_curve(eq7<long double>(), fbars, options<long double>(1e-15L));
    std::size_t spent = 0, pointwise_spent = 0;
    for (std::size_t e : curve.evaluations) spent += e;
    for (std::size_t e : pointwise.evaluations) pointwise_spent += e;
    EXPECT_LT(spent, pointwise_spent / 3);
    const auto reference = eq7<reference_real>();
    for (Eigen::Index k = 0; k < 3000; k += 97) {
        const reference_real truth = closed_form(reference, reference_real(fbars[k]));
        EXPECT_LE(std::abs(static_cast<long double>(reference_real(curve.log_value[k]) - truth)), curve.rel_error[k])
            << static_cast<double>(fbars[k]);
    }
}

TEST(InterpolatedCurve, AllocatesPerPanelNotPerPoint) {
    // The order of the points, their ln F̄ and each panel's series allocate; a
    // point must not. 10 times the points, refilled in place, costs no more
    // allocations than twice as many panels would.
    auto count = [](Eigen::Index points) {
        const Eigen::ArrayXd fbars = Eigen::ArrayXd::LinSpaced(points, 10, 300);
        crushprob::probability_curve<double> curve;
        crushprob::crush_probability_curve_interpolated(eq15<double>(), fbars, curve, options(1e-9));
        const long before = crushprob_test::allocations.load();
        crushprob::crush_probability_curve_interpolated(eq15<double>(), fbars, curve, options(1e-9));
        return crushprob_test::allocations.load() - before;
    };
    const long few = count(10000), many = count(100000);
    EXPECT_GT(few, 0);
    EXPECT_LE(many, 2 * few);
    EXPECT_LT(many, 1000);
}

TEST(InterpolatedCurve, EvaluationsSumToWhatTheCurveCost) {
    // Every evaluation the curve ran, rejected panels' nodes included, is some
    // point's: counted by a force whose every call is tallied.
    std::size_t calls = 0;
    auto force = crushprob::make_callable_force<double>([&calls](double f) {
        ++calls;
        return std::exp(53 * std::log(f + 2.6) - 15 * f - 54);
    });
    const auto strength = crushprob::paper::eq3_strength<double, as_double>();
    const auto scene = crushprob::make_scene(force, strength);
    // 10 N to 1e4 N: ln P falls to −150 at 10 N and saturates above 1000 N, so some panels are rejected.
    const Eigen::ArrayXd fbars = Eigen::exp(Eigen::ArrayXd::LinSpaced(3000, std::log(10.0), std::log(1e4)));
    const auto curve = crushprob::crush_probability_curve_interpolated(scene, fbars, options(1e-9));
    std::size_t reported = 0;
    for (std::size_t e : curve.evaluations) reported += e;
    // A single point's count leaves out the two calls that set its scale (183
    // calls for 181 counted at 10 N), so the tally may exceed the count by
    // twice the points and nodes evaluated, no more; rejected panels' nodes,
    // left out, were a third of the calls here.
    EXPECT_LE(reported, calls);
    EXPECT_GE(double(reported), 0.98 * double(calls));
    double one_by_one = 0;
    for (Eigen::Index k = 0; k < fbars.size(); k += 100) one_by_one += double(crush_probability(scene, fbars[k], options(1e-9)).evaluations);
    // every 100th point, times 100, is the pointwise curve's cost
    EXPECT_LT(double(reported), one_by_one * 100 / 5) << "not interpolated";
}

TEST(InterpolatedCurve, SeriesThatDoNotConvergeCostAtMostHalfAgainTheirPoints) {
    // At 1e-30 in 50 digits, 200 points of Eq. 7 from 10 N to 300 N: degree 64
    // does not reach the tolerance on the span, and its halves would need more
    // nodes than the points repay. The rejected panels' nodes stop at half the
    // points; the points then come one by one, as accurate as ever.
    const auto scene = eq7<reference_real>();
    using ArrayR = Eigen::Array<reference_real, Eigen::Dynamic, 1>;
    ArrayR fbars(200);
    for (Eigen::Index k = 0; k < 200; ++k) fbars[k] = reference_real(10) + reference_real(290) * k / 199;
    const auto tolerance = options(reference_real("1e-30"));
    const auto curve = crushprob::crush_probability_curve_interpolated(scene, fbars, tolerance);
    const auto pointwise = crushprob::crush_probability_curve(scene, fbars, tolerance);
    std::size_t spent = 0, pointwise_spent = 0;
    for (std::size_t e : curve.evaluations) spent += e;
    for (std::size_t e : pointwise.evaluations) pointwise_spent += e;
    EXPECT_LE(double(spent), 1.6 * double(pointwise_spent));
    for (Eigen::Index k = 0; k < 200; k += 7)
        EXPECT_LE(abs(curve.log_value[k] - pointwise.log_value[k]), reference_real("1e-30")) << static_cast<double>(fbars[k]);
}
