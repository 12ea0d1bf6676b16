// The force fits recover the parameters of synthetic samples drawn from each
// model (Eqs. 1, 2 and 11) within three standard errors, report failure when
// they cannot converge, reject bad input by name, and hand back models that
// plug into make_scene.

#include <crushprob/fit/force_fits.hpp>
#include <crushprob/probability.hpp>
#include <crushprob/size/uniform_radius.hpp>
#include <crushprob/strength/characteristic_stress.hpp>
#include <crushprob/strength/weibull.hpp>

#include <crushprob_test_support.hpp>

#include <boost/math/quadrature/gauss_kronrod.hpp>
#include <boost/math/tools/roots.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <optional>
#include <string>
#include <random>
#include <vector>

using crushprob_test::throws_naming;

namespace {

/// f + a ~ Γ(b+1, rate c) truncated to f ≥ 0 is exactly Eq. 1 normalised: draw and reject.
std::vector<double> draw_power_exponential(double a, double b, double c, std::size_t count, std::uint64_t seed) {
    std::mt19937_64 engine(seed);
    std::gamma_distribution<double> shifted(b + 1, 1 / c);
    std::vector<double> f;
    while (f.size() < count) {
        const double x = shifted(engine);
        if (x >= a) f.push_back(x - a);
    }
    return f;
}

void expect_within_three_errors(const crushprob::fitted_parameter& p, double truth) {
    EXPECT_LT(std::abs(p.value - truth), 3 * p.standard_error)
        << p.name << " = " << p.value << " ± " << p.standard_error << ", truth " << truth;
    EXPECT_GT(p.standard_error, 0) << p.name;
}

crushprob::histogram_options unit_normalisation() {
    crushprob::histogram_options options;
    options.normalising_force = 1;  // the drawn f are already normalised
    return options;
}

}  // namespace

TEST(PowerExponentialFit, RecoversEq1FromItsOwnSamples) {
    const double a = 2.6, b = 53, c = 15;
    const double d = crushprob::power_exponential_force<double>(a, b, c, 54).normalised().d();
    const auto h = crushprob::make_force_histogram(draw_power_exponential(a, b, c, 20000, 7), unit_normalisation());
    const auto fit = crushprob::fit_power_exponential(h);
    ASSERT_TRUE(fit.least_squares.converged());
    expect_within_three_errors(fit.parameter("a"), a);
    expect_within_three_errors(fit.parameter("b"), b);
    expect_within_three_errors(fit.parameter("c"), c);
    expect_within_three_errors(fit.parameter("d"), d);
    EXPECT_NEAR(fit.model.mass(), 1.0, 0.02);
    EXPECT_GT(fit.goodness.p_value, 0.001);
    EXPECT_EQ(fit.goodness.degrees_of_freedom, h.bins.size() - 4);
    EXPECT_EQ(fit.covariance.rows(), 4);
}

namespace {

/// A DEM-like sample: a fraction p0 of unloaded grains at f = 0 exactly (rattlers), the rest
/// drawn from Eq. 1 normalised.
std::vector<double> draw_with_unloaded(double a, double b, double c, double p0, std::size_t count, std::uint64_t seed) {
    std::vector<double> f = draw_power_exponential(a, b, c, count, seed);
    std::mt19937_64 engine(seed ^ 0x9e3779b97f4a7c15ULL);
    std::bernoulli_distribution unloaded(p0);
    for (double& x : f)
        if (unloaded(engine)) x = 0;
    return f;
}

/// fig6's binning of the pooled, already normalised samples.
crushprob::histogram_options figure_binning() {
    crushprob::histogram_options options = unit_normalisation();
    options.body_bins = 25;
    options.tail_bins = 10;
    return options;
}

struct eq1_truth {
    double a, b, c, p0;
    /// d of the fitted model: Eq. 1 normalised, scaled to the loaded share 1 − p0.
    double d() const { return crushprob::power_exponential_force<double>(a, b, c, 0).normalised().d() - std::log(1 - p0); }
};

/// Fits `repeats` samples of `count` and checks that every fit converges and that the truth
/// lies inside each parameter's profile-likelihood interval stretched threefold (≈ 3σ on each
/// side, asymmetric as the interval is), and that the 68.3 % intervals cover the truth about
/// 68 % of the time (honest errors). Wald errors are not the criterion: a, b and d lie on a
/// curved ridge, and their estimates are skewed at these sample sizes (docs/fitting.md).
void expect_recovery_over_seeds(const eq1_truth& truth, std::size_t count, int repeats, std::uint64_t first_seed) {
    int covered = 0, intervals = 0;
    for (int r = 0; r < repeats; ++r) {
        const std::uint64_t seed = first_seed + static_cast<std::uint64_t>(r);
        const auto h = crushprob::make_force_histogram(draw_with_unloaded(truth.a, truth.b, truth.c, truth.p0, count, seed),
                                                       figure_binning());
        std::optional<crushprob::force_fit_result<crushprob::power_exponential_force<double>>> result;
        ASSERT_NO_THROW(result.emplace(crushprob::fit_power_exponential(h))) << "seed " << seed;
        const auto& fit = *result;
        const double truths[] = {truth.a, truth.b, truth.c, truth.d()};
        for (std::size_t j = 0; j < 4; ++j) {
            const auto& p = fit.parameters[j];
            ASSERT_FALSE(std::isnan(p.lower) || std::isnan(p.upper)) << p.name << ", seed " << seed;
            EXPECT_LT(p.lower, p.value) << p.name;
            EXPECT_GT(p.upper, p.value) << p.name;
            EXPECT_GT(truths[j], p.value - 3 * (p.value - p.lower)) << p.name << " = " << p.value << " [" << p.lower << ", "
                                                                    << p.upper << "], truth " << truths[j] << ", seed " << seed;
            EXPECT_LT(truths[j], p.value + 3 * (p.upper - p.value)) << p.name << " = " << p.value << " [" << p.lower << ", "
                                                                    << p.upper << "], truth " << truths[j] << ", seed " << seed;
            covered += truths[j] >= p.lower && truths[j] <= p.upper;
            ++intervals;
        }
        if (truth.p0 > 0) {
            expect_within_three_errors(fit.unloaded_fraction, truth.p0);
            EXPECT_EQ(fit.unloaded_count, static_cast<std::size_t>(std::count(h.samples.begin(), h.samples.end(), 0.0)));
        } else {
            EXPECT_EQ(fit.unloaded_count, 0u);
        }
        EXPECT_NEAR(fit.model.mass(), 1 - fit.unloaded_fraction.value, 0.02);
        EXPECT_GT(fit.goodness.p_value, 1e-4);
    }
    // 68.3 % nominal; the bounds are about ±3 binomial standard deviations for 80 intervals.
    const double coverage = double(covered) / intervals;
    std::printf("68.3 %% profile intervals covered the truth in %d of %d cases\n", covered, intervals);
    EXPECT_GT(coverage, 0.52) << covered << " of " << intervals;
    EXPECT_LT(coverage, 0.84) << covered << " of " << intervals;
}

}  // namespace

// The kernel's 2000-sphere run pools about 3500 active grains over three stress levels; its
// paper-scale run has 14 % of them unloaded (f = 0 exactly) at 2 MPa, and the loaded rest has
// mean 1.16, variance 0.51, skewness 0.72: Eq. 1 with a ≈ 0.82, b ≈ 6.7, c ≈ 3.9. Before the
// unloaded grains were set aside, their spike at f = 0 dragged the fit to a near-Gaussian with
// its mode at 0 and b → ∞, where it stalled (fig6 at 2000 spheres, issue 5).
TEST(PowerExponentialFit, RecoversEq1NearTheKernelsParametersWithUnloadedGrains) {
    expect_recovery_over_seeds({0.82, 6.7, 3.9, 0.14}, 3500, 20, 100);
}

TEST(PowerExponentialFit, RecoversEq1NearThePapersParametersAtThePapersSampleSize) {
    // 8943 spheres, about 6600 active grains per level, three levels pooled.
    expect_recovery_over_seeds({2.6, 53, 15, 0.05}, 20000, 10, 300);
}

TEST(PowerExponentialFit, WithoutSettingUnloadedGrainsAsideTheSpikeAtZeroFails) {
    // The spike at f = 0 is no density: fitted as one, Eq. 1 either fails or fits badly.
    const auto h = crushprob::make_force_histogram(draw_with_unloaded(0.82, 6.7, 3.9, 0.14, 3500, 400), figure_binning());
    crushprob::power_exponential_fit_options options;
    options.separate_unloaded = false;
    try {
        const auto fit = crushprob::fit_power_exponential(h, options);
        EXPECT_LT(fit.goodness.p_value, 1e-6) << "a spike at zero fitted as a density";
    } catch (const crushprob::fit_failed& failure) {
        EXPECT_NE(std::string(failure.what()).find("fit_power_exponential"), std::string::npos);
    }
}

TEST(PowerExponentialFit, NormalisingBySampleMeanRescalesTheParameters) {
    // f' = f/s turns (a, b, c, d) into (a/s, b, cs, d − (b+1) ln s): the fit must find that.
    const double a = 2.6, b = 53, c = 15;
    const double d = crushprob::power_exponential_force<double>(a, b, c, 54).normalised().d();
    std::vector<double> forces = draw_power_exponential(a, b, c, 20000, 8);
    for (double& f : forces) f *= 60;  // newtons: F̄ ≈ 61 N
    const auto h = crushprob::make_force_histogram(forces);
    const double s = h.mean_force / 60;
    const auto fit = crushprob::fit_power_exponential(h);
    expect_within_three_errors(fit.parameter("a"), a / s);
    expect_within_three_errors(fit.parameter("b"), b);
    expect_within_three_errors(fit.parameter("c"), c * s);
    expect_within_three_errors(fit.parameter("d"), d - (b + 1) * std::log(s));
    EXPECT_NEAR(fit.model.normalised().mean(), 1.0, 0.01);  // the mean of f = F/F̄ is one by construction
}

TEST(PowerExponentialFit, APaperStartingPointConvergesToTheSameFit) {
    const auto h = crushprob::make_force_histogram(draw_power_exponential(2.6, 53, 15, 10000, 9), unit_normalisation());
    const auto from_moments = crushprob::fit_power_exponential(h);
    crushprob::power_exponential_fit_options options;
    options.initial_guess = crushprob::power_exponential_force<double>(2.6, 53, 15, 54);
    const auto from_paper = crushprob::fit_power_exponential(h, options);
    for (const char* name : {"a", "b", "c", "d"})
        EXPECT_NEAR(from_paper.parameter(name).value, from_moments.parameter(name).value,
                    1e-3 * from_moments.parameter(name).standard_error) << name;
}

TEST(PowerExponentialFit, AFitThatCannotConvergeThrowsInsteadOfReturningTheGuess) {
    const auto h = crushprob::make_force_histogram(draw_power_exponential(2.6, 53, 15, 5000, 10), unit_normalisation());
    crushprob::power_exponential_fit_options options;
    options.least_squares.max_iterations = 1;
    options.initial_guess = crushprob::power_exponential_force<double>(0.5, 3, 4, 1);
    EXPECT_TRUE(throws_naming<crushprob::fit_failed>([&] { crushprob::fit_power_exponential(h, options); },
                                                     {"fit_power_exponential", "fit failed", "iteration limit"}));
    try {
        crushprob::fit_power_exponential(h, options);
    } catch (const crushprob::fit_failed& failure) {
        EXPECT_EQ(failure.status(), crushprob::fit_status::iteration_limit);
    }
}

TEST(ForceFits, RejectTooFewSamples) {
    const auto few = crushprob::make_force_histogram(draw_power_exponential(2.6, 53, 15, 30, 23), unit_normalisation());
    EXPECT_TRUE(throws_naming<crushprob::invalid_parameter>([&] { crushprob::fit_power_exponential(few); },
                                                            {"fit_power_exponential", "samples", "30"}));
    auto options = unit_normalisation();
    options.tail_start = 0.5;
    options.tail_bins = 40;
    options.min_tail_count = 1;  // three sparse top bins hold fewer than 10 samples
    const auto thin = crushprob::make_force_histogram(draw_power_exponential(2.6, 53, 15, 200, 24), options);
    EXPECT_TRUE(throws_naming<crushprob::invalid_parameter>(
        [&] { crushprob::fit_exponential_tail(thin, thin.edges[thin.edges.size() - 4]); }, {"f0", "at least 10 samples"}));
    const auto pairs = crushprob::make_force_radius_histogram({1.0, 2.0, 1.5}, {1e-3, 2e-3, 1.5e-3});
    EXPECT_TRUE(throws_naming<crushprob::invalid_parameter>([&] { crushprob::fit_two_regime(pairs); },
                                                            {"fit_two_regime", "samples", "3"}));
}

TEST(PowerExponentialFit, ALeftSkewedSampleHasNoEq1FitAndSaysSo) {
    // A left-skewed sample (a reflected gamma) lies beyond Eq. 1's family: its best fit would need
    // negative skewness, past the Gaussian limit b → ∞.
    std::mt19937_64 engine(12);
    std::gamma_distribution<double> gamma(20, 0.05);
    std::vector<double> f(20000);
    for (double& x : f) x = std::max(3.0 - gamma(engine) * 2, 0.0);
    const auto h = crushprob::make_force_histogram(f);
    EXPECT_TRUE(throws_naming<crushprob::fit_failed>([&] { crushprob::fit_power_exponential(h); },
                                                     {"fit_power_exponential", "fit failed", "Gaussian limit"}));
}

TEST(ExponentialTailFit, RecoversEq2AboveF0) {
    // A fraction q of the samples is f0 + Exp(β), the rest uniform below f0: above f0 the
    // density relative to all samples is α e^{−βf} with α = q β e^{β f0}.
    const double beta = 3.77, f0 = 2.0, q = 0.1;
    std::mt19937_64 engine(21);
    std::exponential_distribution<double> excess(beta);
    std::uniform_real_distribution<double> body(0, f0), unit(0, 1);
    std::vector<double> f(20000);
    for (double& x : f) x = unit(engine) < q ? f0 + excess(engine) : body(engine);
    auto options = unit_normalisation();
    options.tail_start = f0;
    const auto h = crushprob::make_force_histogram(f, options);
    const auto fit = crushprob::fit_exponential_tail(h, f0);
    expect_within_three_errors(fit.parameter("alpha"), q * beta * std::exp(beta * f0));
    expect_within_three_errors(fit.parameter("beta"), beta);
    EXPECT_EQ(fit.model.domain_lower(), f0);
    EXPECT_NEAR(fit.model.mass(), q, 0.01);  // the tail's share of the samples
    EXPECT_GT(fit.goodness.p_value, 0.001);
}

TEST(ExponentialTailFit, RejectsF0OutsideTheData) {
    const auto h = crushprob::make_force_histogram(draw_power_exponential(2.6, 53, 15, 3000, 22), unit_normalisation());
    const double nan = std::numeric_limits<double>::quiet_NaN();
    using crushprob::fit_exponential_tail;
    EXPECT_TRUE(throws_naming<crushprob::invalid_parameter>([&] { fit_exponential_tail(h, -0.5); }, {"f0", "-0.5"}));
    EXPECT_TRUE(throws_naming<crushprob::invalid_parameter>([&] { fit_exponential_tail(h, nan); }, {"f0", "nan"}));
    EXPECT_TRUE(throws_naming<crushprob::invalid_parameter>([&] { fit_exponential_tail(h, 50.0); }, {"f0", "50", "largest"}));
    const double near_top = h.edges[h.edges.size() - 2];
    EXPECT_TRUE(throws_naming<crushprob::invalid_parameter>([&] { fit_exponential_tail(h, near_top); }, {"f0", "at least 3 bins"}));
}

namespace {

/// Samples of the joint pdf G(f, I)/M_tot on f ≥ 0, I ∈ [0, 1]: I by rejection from its
/// marginal M(I) = S(0 | I), then f by inverting the conditional survival.
struct joint_sample {
    std::vector<double> f, radius;
    double total_mass = 0;
};

joint_sample draw_two_regime(const crushprob::two_regime_force<double>& g, std::size_t count, std::uint64_t seed) {
    joint_sample out;
    out.total_mass = boost::math::quadrature::gauss_kronrod<double, 31>::integrate([&](double i) { return g.mass(i); }, 0.0, 1.0);
    double bound = 0;
    for (int k = 0; k <= 100; ++k) bound = std::max(bound, g.mass(k / 100.0));
    bound *= 1.05;
    std::mt19937_64 engine(seed);
    std::uniform_real_distribution<double> unit(0, 1);
    while (out.f.size() < count) {
        const double index = unit(engine);
        if (unit(engine) * bound > g.mass(index)) continue;
        const double target = std::log(unit(engine)) + g.log_survival(0, index);
        auto above = [&](double x) { return g.log_survival(x, index) - target; };
        double hi = 1;
        while (above(hi) > 0) hi *= 2;
        std::uintmax_t iterations = 100;
        const auto root = boost::math::tools::toms748_solve(above, 0.0, hi, boost::math::tools::eps_tolerance<double>(40), iterations);
        out.f.push_back((root.first + root.second) / 2);
        out.radius.push_back(1e-3 * (1 + index));
    }
    return out;
}

}  // namespace

TEST(TwoRegimeFit, RecoversEq11FromJointSamples) {
    const crushprob::two_regime_force<double> truth(0.8, 0.45, 0.30, 15.0, -4.2, -35.0, 0.9);
    const joint_sample s = draw_two_regime(truth, 30000, 31);
    auto options = unit_normalisation();
    options.radius_bins = 5;
    options.radius_min = 1e-3;
    options.radius_max = 2e-3;
    const auto h = crushprob::make_force_radius_histogram(s.f, s.radius, options);
    const auto fit = crushprob::fit_two_regime(h);  // starts from the paper's values
    // The fit is of the joint density, whose mass is one: the amplitudes come out divided by M_tot.
    expect_within_three_errors(fit.parameter("A1"), truth.A1() / s.total_mass);
    expect_within_three_errors(fit.parameter("mu"), truth.mu());
    expect_within_three_errors(fit.parameter("sigma"), truth.sigma());
    expect_within_three_errors(fit.parameter("A2"), truth.A2() / s.total_mass);
    expect_within_three_errors(fit.parameter("B2"), truth.B2());
    expect_within_three_errors(fit.parameter("theta_deg"), truth.theta_deg());
    EXPECT_EQ(fit.model.u_break(), 0.9);
    EXPECT_GT(fit.goodness.p_value, 0.001);
    EXPECT_EQ(fit.goodness.bins, h.cells.size());
}

TEST(TwoRegimeFit, SetsUnloadedGrainsAsideAndRecoversEq11) {
    const crushprob::two_regime_force<double> truth(0.8, 0.45, 0.30, 15.0, -4.2, -35.0, 0.9);
    joint_sample s = draw_two_regime(truth, 30000, 34);
    const double p0 = 0.1;
    std::mt19937_64 engine(35);
    std::bernoulli_distribution unloaded(p0);
    for (double& f : s.f)
        if (unloaded(engine)) f = 0;
    auto options = unit_normalisation();
    options.radius_bins = 5;
    options.radius_min = 1e-3;
    options.radius_max = 2e-3;
    const auto h = crushprob::make_force_radius_histogram(s.f, s.radius, options);
    const auto fit = crushprob::fit_two_regime(h);
    // The loaded grains hold 1 − p0 of the joint mass: the amplitudes come out scaled by (1 − p0)/M_tot.
    expect_within_three_errors(fit.unloaded_fraction, p0);
    expect_within_three_errors(fit.parameter("A1"), truth.A1() * (1 - p0) / s.total_mass);
    expect_within_three_errors(fit.parameter("mu"), truth.mu());
    expect_within_three_errors(fit.parameter("sigma"), truth.sigma());
    expect_within_three_errors(fit.parameter("A2"), truth.A2() * (1 - p0) / s.total_mass);
    expect_within_three_errors(fit.parameter("B2"), truth.B2());
    expect_within_three_errors(fit.parameter("theta_deg"), truth.theta_deg());
    EXPECT_GT(fit.goodness.p_value, 0.001);
    EXPECT_EQ(fit.unloaded_count, static_cast<std::size_t>(std::count(s.f.begin(), s.f.end(), 0.0)));
}

TEST(TwoRegimeFit, FittedModelPlugsIntoASizeDependentScene) {
    const crushprob::two_regime_force<double> truth(0.74, 0.40, 0.34, 20.3, -4.67, -41.6, 0.9);
    const joint_sample s = draw_two_regime(truth, 5000, 33);
    const auto fit = crushprob::fit_two_regime(crushprob::make_force_radius_histogram(s.f, s.radius));
    const auto scene = crushprob::make_scene(fit.model.normalised(), crushprob::characteristic_stress_strength<double>(40e6),
                                             crushprob::uniform_radius<double>(1e-3, 2e-3));
    const auto p = crushprob::crush_probability(scene, 80.0);
    EXPECT_GT(p.value, 0);
    EXPECT_LT(p.value, 1);
}

TEST(PowerExponentialFit, ObservedCountWeightingIsASinglePass) {
    const auto h = crushprob::make_force_histogram(draw_power_exponential(2.6, 53, 15, 20000, 11), unit_normalisation());
    crushprob::power_exponential_fit_options options;
    options.weighting = crushprob::count_weighting::observed;
    const auto neyman = crushprob::fit_power_exponential(h, options);
    const auto poisson = crushprob::fit_power_exponential(h);
    EXPECT_EQ(neyman.passes, 1u);
    EXPECT_GT(poisson.passes, 1u);
    // With 20 000 samples the two weightings differ by well under a standard error.
    for (const char* name : {"a", "b", "c"})
        EXPECT_LT(std::abs(neyman.parameter(name).value - poisson.parameter(name).value), poisson.parameter(name).standard_error)
            << name;
}

TEST(TwoRegimeFit, AFitThatCannotConvergeThrows) {
    const crushprob::two_regime_force<double> truth(0.8, 0.45, 0.30, 15.0, -4.2, -35.0, 0.9);
    const joint_sample s = draw_two_regime(truth, 3000, 32);
    const auto h = crushprob::make_force_radius_histogram(s.f, s.radius);
    crushprob::two_regime_fit_options options;
    options.least_squares.max_iterations = 1;
    EXPECT_TRUE(throws_naming<crushprob::fit_failed>([&] { crushprob::fit_two_regime(h, options); },
                                                     {"fit_two_regime", "fit failed"}));
    options.u_break = std::numeric_limits<double>::infinity();
    EXPECT_TRUE(throws_naming<crushprob::invalid_parameter>([&] { crushprob::fit_two_regime(h, options); },
                                                            {"u_break", "inf"}));
}

TEST(ForceFits, FittedModelsPlugIntoAScene) {
    const auto h = crushprob::make_force_histogram(draw_power_exponential(2.6, 53, 15, 5000, 41), unit_normalisation());
    const auto body = crushprob::fit_power_exponential(h);
    const auto tail = crushprob::fit_exponential_tail(h, 2.0);
    const crushprob::weibull_strength<double> strength(5.0, 400.0);
    const auto p_body = crushprob::crush_probability(crushprob::make_scene(body.model.normalised(), strength), 150.0);
    const auto p_tail = crushprob::crush_probability(crushprob::make_scene(tail.model, strength), 60.0);
    EXPECT_GT(p_body.value, 0);
    EXPECT_LT(p_body.value, 1);
    EXPECT_GT(p_tail.value, 0);
    EXPECT_LT(p_tail.value, 1);
}
