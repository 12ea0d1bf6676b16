// Speed against error (issue 4): for each scene and requested tolerance, the
// time per F̄ point and the largest relative error against the 50-digit
// instantiation, for crushprob and, in the same binary and run, for the
// nested adaptive GSL quadrature of the raw pdfs a user would write without it.
//
//   crushprob_bench [--references=FILE] [--points=N] [--baseline-points=N]
//                   [--slow-baseline-points=N] [--repetitions=N] [--curve-points=N]
//                   [--paired-rounds=N] [Google Benchmark flags]
//
// Besides Google Benchmark's medians, each row's speed-up is also measured
// paired: passes of the library and of the baseline alternate, and the median
// of the per-round ratios is printed. The machine's speed drifts by up to half
// within a run; a drift slower than a round falls on both sides of its ratio.
// The curves are paired with single points over the same F̄ in the same way.
//
// A second table times curves of --curve-points F̄ (10⁵) filled by
// crush_probability_curve_interpolated at each tolerance, beside the baseline's
// single points, with their error at 30 of their points and their evaluations
// per point.
//
// The 50-digit references are slow to compute; they are cached in FILE
// (default crushprob_bench_references.txt in the working directory), keyed by
// scene and F̄, and recomputed only for keys the file lacks.

#include <crushprob/force/callable.hpp>
#include <crushprob/force/exponential_tail.hpp>
#include <crushprob/force/power_exponential.hpp>
#include <crushprob/force/two_regime.hpp>
#include <crushprob/interpolated_curve.hpp>
#include <crushprob/probability.hpp>
#include <crushprob/size/uniform_radius.hpp>
#include <crushprob/strength/callable.hpp>
#include <crushprob/strength/characteristic_stress.hpp>
#include <crushprob/strength/power_law.hpp>
#include <crushprob/strength/weibull_characteristic_stress.hpp>

#include <benchmark/benchmark.h>
#include <boost/multiprecision/cpp_bin_float.hpp>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

namespace {

using reference_real = boost::multiprecision::cpp_bin_float_50;

// ---------------------------------------------------------------- scenes

template <class Real>
crushprob::power_law_strength<Real> eq3() {
    return {Real(0.0395), Real(-0.5), Real(160), Real(640)};
}
template <class Real>
crushprob::power_exponential_force<Real> eq1() {
    return {Real(2.6), Real(53), Real(15), Real(54)};
}
template <class Real>
crushprob::two_regime_force<Real> eq11() {
    return {Real(0.74), Real(0.40), Real(0.34), Real(20.3), Real(-4.67), Real(-41.6), Real(0.9)};
}
template <class Real>
crushprob::uniform_radius<Real> dem_radii() {
    return {Real(1e-3), Real(2e-3)};
}

template <class Real>
auto eq7_scene() { return crushprob::make_scene(eq1<Real>(), eq3<Real>()); }
template <class Real>
auto eq7_normalised_scene() { return crushprob::make_scene(eq1<Real>().normalised(), eq3<Real>()); }
template <class Real>
auto eq8_scene() {
    return crushprob::make_scene(crushprob::exponential_tail_force<Real>(Real(247), Real(3.77), Real(2)), eq3<Real>());
}
template <class Real>
auto eq15_scene() {
    return crushprob::make_scene(eq11<Real>(), crushprob::characteristic_stress_strength<Real>(Real(40e6)), dem_radii<Real>());
}
template <class Real>
auto eq13_scene() {
    return crushprob::make_scene(
        eq11<Real>(), crushprob::weibull_characteristic_stress_strength<Real>(Real(3), Real(40e6), Real(1.5e-3)),
        dem_radii<Real>());
}

// The raw pdfs as a user would type them (Eq. 1 in log form: (f+a)^53 overflows).
double eq1_pdf(double f) { return std::exp(53 * std::log(f + 2.6) - 15 * f - 54); }
double eq3_pdf(double phi) { return 0.0395 / std::sqrt(phi); }
double eq3_cdf(double phi) { return 2 * 0.0395 * (std::sqrt(phi) - std::sqrt(160.0)); }

// Eq. 1 and Eq. 3 again, as plain user callables: no closed form reaches the library.
auto callable_scene() {
    auto force = crushprob::make_callable_force<double>([](double f) { return eq1_pdf(f); });
    auto strength = crushprob::make_callable_strength<double>([](double phi) { return eq3_pdf(phi); },
                                                              [](double phi) { return eq3_cdf(phi); }, 160.0, 640.0);
    return crushprob::make_scene(force, strength);
}

// ------------------------------------------------------- the GSL baseline

/// Adaptive GSL integrals nested as deep as a scene needs, one workspace per
/// level, allocated once (as a careful user would).
class gsl_nest {
public:
    explicit gsl_nest(double tolerance) : tolerance_(tolerance) {
        for (auto*& w : workspace_) w = gsl_integration_workspace_alloc(limit);
    }
    ~gsl_nest() {
        for (auto* w : workspace_) gsl_integration_workspace_free(w);
    }
    gsl_nest(const gsl_nest&) = delete;
    gsl_nest& operator=(const gsl_nest&) = delete;

    template <class F>
    double qag(int level, F&& f, double a, double b) {
        gsl_function g{&call<std::decay_t<F>>, &f};
        double value = 0, error = 0;
        note(gsl_integration_qag(&g, a, b, 0, tolerance_, limit, GSL_INTEG_GAUSS21, workspace_[level], &value, &error));
        return value;
    }
    template <class F>
    double qagiu(int level, F&& f, double a) {
        gsl_function g{&call<std::decay_t<F>>, &f};
        double value = 0, error = 0;
        note(gsl_integration_qagiu(&g, a, 0, tolerance_, limit, workspace_[level], &value, &error));
        return value;
    }
    /// GSL calls that returned an error status since the last reset.
    std::size_t failures = 0;
    /// Evaluations of the raw pdfs.
    std::size_t evaluations = 0;

private:
    static constexpr std::size_t limit = 1000;
    template <class F>
    static double call(double x, void* p) { return (*static_cast<F*>(p))(x); }
    void note(int status) { failures += status != GSL_SUCCESS; }
    double tolerance_;
    gsl_integration_workspace* workspace_[3];
};

/// P = ∫ h(Φ) ∫_{Φ/F̄}^∞ g(f) df dΦ over Eq. 3's support.
template <class Pdf>
double baseline_power_law(gsl_nest& nest, Pdf&& force_pdf, double fbar) {
    return nest.qag(0, [&](double phi) {
        ++nest.evaluations;
        const double tail = nest.qagiu(1, [&](double f) { ++nest.evaluations; return force_pdf(f); }, phi / fbar);
        return eq3_pdf(phi) * tail;
    }, 160.0, 640.0);
}

/// Eq. 11 as printed, and its survival by quadrature split at the regime break u = 0.9.
struct eq11_raw {
    double cos_t = std::cos(-41.6 * M_PI / 180), sin_t = std::sin(-41.6 * M_PI / 180);
    double pdf(double f, double index) const {
        const double u = f * cos_t + index * sin_t;
        if (u <= 0.9) return 0.74 / (0.34 * std::sqrt(2 * M_PI)) * std::exp(-(u - 0.4) * (u - 0.4) / (2 * 0.34 * 0.34));
        return 20.3 * std::exp(-4.67 * u);
    }
    double break_point(double index) const { return (0.9 - index * sin_t) / cos_t; }
    double survival(gsl_nest& nest, int level, double x, double index) const {
        auto g = [&](double f) { ++nest.evaluations; return pdf(f, index); };
        const double fb = break_point(index);
        if (x >= fb) return nest.qagiu(level, g, x);
        return nest.qag(level, g, x, fb) + nest.qagiu(level, g, fb);
    }
};

double radius_of(double index) { return 1e-3 + index * 1e-3; }

double baseline_eq15(gsl_nest& nest, double fbar) {
    const eq11_raw g;
    return nest.qag(0, [&](double index) {
        const double r = radius_of(index);
        return g.survival(nest, 1, 4 * 40e6 * r * r / fbar, index);
    }, 0.0, 1.0);
}

double baseline_eq13(gsl_nest& nest, double fbar) {
    const eq11_raw g;
    return nest.qag(0, [&](double index) {
        const double r = radius_of(index);
        const double scale = 4 * 40e6 * r * r * std::pow(r / 1.5e-3, -1.0);  // size effect R^{-3/m}, m = 3
        auto inner = [&](double phi) {
            const double z = phi / scale;
            const double h = 3 / scale * z * z * std::exp(-z * z * z);
            return h * g.survival(nest, 2, phi / fbar, index);
        };
        // The survival kinks where Φ/F̄ crosses the regime break: split there too.
        const double kink = g.break_point(index) * fbar;
        return nest.qag(1, inner, 0.0, kink) + nest.qagiu(1, inner, kink);
    }, 0.0, 1.0);
}

// ------------------------------------------------------ references, cached

class reference_cache {
public:
    explicit reference_cache(std::string path) : path_(std::move(path)) {
        std::ifstream in(path_);
        std::string key, value;
        while (in >> key >> value) values_[key] = reference_real(value);
    }
    template <class Compute>
    reference_real get(const std::string& scene, double fbar, Compute&& compute) {
        char buffer[64];
        std::snprintf(buffer, sizeof buffer, "%a", fbar);
        const std::string key = scene + "@" + buffer;
        auto it = values_.find(key);
        if (it != values_.end()) return it->second;
        const reference_real value = compute(reference_real(fbar));
        values_[key] = value;
        std::ofstream out(path_, std::ios::app);
        out << key << ' ' << value.str(50, std::ios_base::scientific) << '\n';
        return value;
    }

private:
    std::string path_;
    std::map<std::string, reference_real> values_;
};

/// |P − P_ref| / P_ref, or the error of ln P relative to max(1, |ln P_ref|)
/// where P_ref is below the normal doubles.
double error_against(double value, double log_value, const reference_real& log_reference) {
    if (log_reference > std::log(1e-300)) {
        const reference_real ref = exp(log_reference);
        return static_cast<double>(abs((reference_real(value) - ref) / ref));
    }
    const reference_real scale = std::max(reference_real(1), reference_real(abs(log_reference)));
    return static_cast<double>(abs(reference_real(log_value) - log_reference) / scale);
}

// ------------------------------------------------------------ the cases

/// The median and quartiles of a paired measurement's per-round ratios, and its
/// rounds; NaN where none was made.
struct paired_quartiles {
    double median = std::nan(""), lower = std::nan(""), upper = std::nan("");
    int rounds = 0;
};

struct row {
    std::string scene;
    double tolerance = 0;
    double error = 0, baseline_error = 0;
    double evaluations = 0, baseline_evaluations = 0;
    std::size_t baseline_failures = 0;
    std::size_t points = 0, baseline_points = 0;
    double ns = 0, baseline_ns = 0;  // filled from the benchmark runs
    // One pass over the grid each, for the paired measurement.
    std::function<void()> library_pass, baseline_pass;
    paired_quartiles paired;
    std::string paired_partner;  // the tolerance of the crushprob row paired with this baseline
};

std::vector<row> rows;

struct settings {
    std::string references = "crushprob_bench_references.txt";
    int points = 30;
    int baseline_points = 30;
    // Eq. 13's triple nest on the whole grid too: errors near rounding compare only
    // over the same points (on 3 of them GSL's largest was 2.2e-16).
    int slow_baseline_points = 30;
    int repetitions = 5;
    long curve_points = 100000;
    int paired_rounds = 21;
};

std::vector<double> grid(double first, double last, int n) {
    std::vector<double> out;
    for (int k = 0; k < n; ++k) out.push_back(n == 1 ? first : first + (last - first) * k / (n - 1));
    return out;
}

const double tolerances[] = {1e-4, 1e-6, 1e-9, 1e-12};

/// Registers the library and the baseline benchmarks of one scene at every
/// tolerance, and measures their errors and costs (outside the timed loops).
template <class Scene, class LogReference, class Baseline>
void add_case(const std::string& name, const std::string& reference_key, const Scene& scene, double last_fbar, LogReference&& log_reference,
              Baseline&& baseline, int baseline_points, reference_cache& cache, const settings& s) {
    const std::vector<double> fbars = grid(10, last_fbar, s.points);
    const std::vector<double> baseline_fbars = grid(10, last_fbar, baseline_points);
    std::map<double, reference_real> logs;
    for (double f : fbars) logs[f] = cache.get(reference_key, f, log_reference);
    for (double f : baseline_fbars) logs[f] = cache.get(reference_key, f, log_reference);
    for (double tol : tolerances) {
        row r;
        r.scene = name;
        r.tolerance = tol;
        r.points = fbars.size();
        r.baseline_points = baseline_fbars.size();
        crushprob::evaluation_options<double> options;
        options.relative_tolerance = tol;
        for (double f : fbars) {
            const auto p = crush_probability(scene, f, options);
            r.error = std::max(r.error, error_against(p.value, p.log_value, logs[f]));
            r.evaluations += double(p.evaluations) / double(fbars.size());
        }
        gsl_nest nest(tol);
        for (double f : baseline_fbars) {
            nest.evaluations = 0;
            const double p = baseline(nest, f);
            r.baseline_error = std::max(r.baseline_error, error_against(p, std::log(p), logs[f]));
            r.baseline_evaluations += double(nest.evaluations) / double(baseline_fbars.size());
        }
        r.baseline_failures = nest.failures;
        r.library_pass = [scene, fbars, options] {
            for (double f : fbars) benchmark::DoNotOptimize(crush_probability(scene, f, options).value);
        };
        // Its workspaces allocated once, as in the baseline a user would write.
        const auto pass_nest = std::make_shared<gsl_nest>(tol);
        r.baseline_pass = [baseline, baseline_fbars, pass_nest] {
            for (double f : baseline_fbars) benchmark::DoNotOptimize(baseline(*pass_nest, f));
        };
        rows.push_back(r);
    }
    for (std::size_t k = rows.size() - std::size(tolerances); k < rows.size(); ++k) {
        const double tol = rows[k].tolerance;
        char label[96];
        std::snprintf(label, sizeof label, "%s/tol:%.0e", name.c_str(), tol);
        const std::string library_name = std::string(label) + "/crushprob";
        const std::string baseline_name = std::string(label) + "/gsl_nested";
        // The passes the paired measurement times, so that both measure the same loop.
        const auto timed = [](std::function<void()> pass, std::size_t points) {
            return [pass = std::move(pass), points](benchmark::State& state) {
                for (auto _ : state) pass();
                state.counters["points"] = double(points);
            };
        };
        benchmark::RegisterBenchmark(library_name.c_str(), timed(rows[k].library_pass, rows[k].points))
            ->Repetitions(s.repetitions)->ReportAggregatesOnly(true)->MinTime(0.05);
        benchmark::RegisterBenchmark(baseline_name.c_str(), timed(rows[k].baseline_pass, rows[k].baseline_points))
            ->Repetitions(s.repetitions)->ReportAggregatesOnly(true)->MinTime(0.05);
    }
}

/// Curves: crush_probability_curve over `points` F̄ at 1e-12, to compare with the
/// single points of the table (a curve must cost no more per point): a fresh
/// curve per pass (allocation and first-touch page faults included) and one
/// curve refilled in place (its storage reused, as when many curves are computed).
struct curve_row {
    std::string scene;
    long points = 0;
    // One pass each of the curve refilled in place and of single points over the
    // same F̄, for the paired ratio.
    std::function<void()> reused_curve_pass, single_points_pass;
    paired_quartiles paired;
};
std::vector<curve_row> curve_rows;

template <class Scene>
void add_curve(const std::string& name, const Scene& scene, double last_fbar, long points) {
    Eigen::ArrayXd fbars = Eigen::ArrayXd::LinSpaced(points, 10, last_fbar);
    crushprob::evaluation_options<double> options;
    options.relative_tolerance = 1e-12;
    curve_row c;
    c.scene = name;
    c.points = points;
    const auto stored = std::make_shared<crushprob::probability_curve<double>>();
    c.reused_curve_pass = [scene, fbars, options, stored] {
        crushprob::crush_probability_curve(scene, fbars, *stored, options);
        benchmark::DoNotOptimize(stored->value.sum());
    };
    // The single points' results kept, as a user keeps them: the curve's stores
    // are then on both sides of the ratio (they cost it 4-6 % at 10⁵ points of
    // the closed forms against single points whose results were dropped).
    const auto kept = std::make_shared<std::vector<crushprob::probability_result<double>>>(std::size_t(points));
    c.single_points_pass = [scene, fbars, options, kept] {
        for (Eigen::Index k = 0; k < fbars.size(); ++k)
            (*kept)[std::size_t(k)] = crush_probability(scene, fbars[k], options);
        benchmark::DoNotOptimize(kept->data());
        benchmark::ClobberMemory();
    };
    c.reused_curve_pass();  // the curve's storage allocated outside the timing
    const std::string bench_name = name + "/curve";
    benchmark::RegisterBenchmark(bench_name.c_str(), [scene, fbars, options](benchmark::State& state) {
        for (auto _ : state) benchmark::DoNotOptimize(crushprob::crush_probability_curve(scene, fbars, options).value.sum());
        state.counters["points"] = double(fbars.size());
    })->Repetitions(3)->ReportAggregatesOnly(true)->Iterations(1);
    const std::string reuse_name = name + "/curve_reused";
    benchmark::RegisterBenchmark(reuse_name.c_str(), [pass = c.reused_curve_pass, points](benchmark::State& state) {
        for (auto _ : state) pass();
        state.counters["points"] = double(points);
    })->Repetitions(3)->ReportAggregatesOnly(true)->Iterations(1);
    curve_rows.push_back(std::move(c));
}

/// Interpolated curves (crush_probability_curve_interpolated) of `points` F̄ from
/// 10 N to `last_fbar` at every tolerance: their time per point beside the
/// baseline's single points of the same scene and tolerance, their error at 30
/// of their points (at odd multiples of a sixtieth of the span, unrelated to the
/// nodes) against the 50-digit references, and their evaluations per point.
struct interpolated_row {
    std::string scene, label;  // label: the benchmark's name
    double tolerance = 0, error = 0, evaluations = 0, ns = 0;
    long points = 0;
};
std::vector<interpolated_row> interpolated_rows;

template <class Scene, class LogReference>
void add_interpolated_curve(const std::string& name, const std::string& reference_key, const Scene& scene, double last_fbar,
                            LogReference&& log_reference, long points, reference_cache& cache) {
    const Eigen::ArrayXd fbars = Eigen::ArrayXd::LinSpaced(points, 10, last_fbar);
    for (double tol : tolerances) {
        interpolated_row r;
        r.scene = name;
        r.tolerance = tol;
        r.points = points;
        crushprob::evaluation_options<double> options;
        options.relative_tolerance = tol;
        const auto curve = crushprob::crush_probability_curve_interpolated(scene, fbars, options);
        for (std::size_t e : curve.evaluations) r.evaluations += double(e);
        r.evaluations /= double(points);
        for (long j = 0; j < 30; ++j) {
            const Eigen::Index k = Eigen::Index((2 * j + 1) * (points - 1) / 60);
            r.error = std::max(r.error, error_against(curve.value[k], curve.log_value[k], cache.get(reference_key, fbars[k], log_reference)));
        }
        char label[96];
        std::snprintf(label, sizeof label, "%s/tol:%.0e/interpolated_curve", name.c_str(), tol);
        r.label = label;
        interpolated_rows.push_back(r);
        benchmark::RegisterBenchmark(label, [scene, fbars, options](benchmark::State& state) {
            crushprob::probability_curve<double> curve;
            for (auto _ : state) {
                crushprob::crush_probability_curve_interpolated(scene, fbars, curve, options);
                benchmark::DoNotOptimize(curve.value.sum());
            }
            state.counters["points"] = double(fbars.size());
        })->Repetitions(5)->ReportAggregatesOnly(true)->MinTime(0.05);
    }
}

/// Keeps the median CPU time per point of every benchmark (CPU time: the machine is shared).
class table_reporter : public benchmark::ConsoleReporter {
public:
    void ReportRuns(const std::vector<Run>& runs) override {
        ConsoleReporter::ReportRuns(runs);
        for (const auto& run : runs) {
            const bool single = run.run_type == Run::RT_Iteration && run.repetitions <= 1;
            if (!single && run.aggregate_name != "median") continue;
            std::string name = run.run_name.function_name;
            const double points = run.counters.count("points") ? double(run.counters.at("points")) : 1.0;
            const double ns = run.GetAdjustedCPUTime() * benchmark::GetTimeUnitMultiplier(benchmark::kNanosecond) /
                              benchmark::GetTimeUnitMultiplier(run.time_unit) / points;
            ns_per_point[name] = ns;
        }
    }
    std::map<std::string, double> ns_per_point;
};

void take_medians(const table_reporter& reporter) {
    for (auto& r : rows) {
        char label[96];
        std::snprintf(label, sizeof label, "%s/tol:%.0e", r.scene.c_str(), r.tolerance);
        auto find = [&](const std::string& suffix) {
            auto it = reporter.ns_per_point.find(std::string(label) + suffix);
            return it == reporter.ns_per_point.end() ? std::nan("") : it->second;
        };
        r.ns = find("/crushprob");
        r.baseline_ns = find("/gsl_nested");
    }
    for (auto& r : interpolated_rows) {
        auto it = reporter.ns_per_point.find(r.label);
        r.ns = it == reporter.ns_per_point.end() ? std::nan("") : it->second;
    }
}

/// The crushprob row compared with r's baseline at equal or better error: r's
/// own where its error is no larger, else the cheapest of the scene that is;
/// null where none is.
const row* equal_error_partner(const row& r) {
    if (r.error <= r.baseline_error) return &r;
    const row* best = nullptr;
    for (const auto& other : rows)
        if (other.scene == r.scene && other.error <= r.baseline_error && (!best || other.ns < best->ns)) best = &other;
    return best;
}

double cpu_seconds() {
    timespec t{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

/// Times `numerator` and `denominator` alternately for `rounds` rounds, the order
/// swapped every round, and returns the quartiles of the per-round ratios of
/// their times, each multiplied by `scale` (the ratio of their work per pass).
template <class Numerator, class Denominator>
paired_quartiles alternate(int rounds, Numerator&& numerator, Denominator&& denominator, double scale) {
    std::vector<double> ratios;
    for (int round = 0; round < rounds; ++round) {
        double numerator_seconds = 0, denominator_seconds = 0;
        for (int side = 0; side < 2; ++side) {
            const bool denominator_turn = (side == 0) == (round % 2 == 0);
            const double start = cpu_seconds();
            if (denominator_turn)
                denominator();
            else
                numerator();
            (denominator_turn ? denominator_seconds : numerator_seconds) = cpu_seconds() - start;
        }
        ratios.push_back(numerator_seconds / std::max(denominator_seconds, 1e-12) * scale);
    }
    std::sort(ratios.begin(), ratios.end());
    const auto quantile = [&](double q) { return ratios[std::size_t(q * double(ratios.size() - 1) + 0.5)]; };
    return {quantile(0.5), quantile(0.25), quantile(0.75), rounds};
}

/// Alternates passes of the baseline and of its equal-error partner, about two
/// seconds of CPU per row (at least 5 rounds, at most `max_rounds`), the order
/// swapped every round; the library's pass is repeated to a quarter of the
/// baseline's so that a timer tick or an interrupt weighs little on it.
void measure_paired(int max_rounds) {
    if (max_rounds <= 0) return;
    for (auto& r : rows) {
        const row* partner = equal_error_partner(r);
        if (!partner) continue;
        char tolerance[16];
        std::snprintf(tolerance, sizeof tolerance, "%.0e", partner->tolerance);
        r.paired_partner = tolerance;
        double start = cpu_seconds();
        r.baseline_pass();
        const double baseline_seconds = cpu_seconds() - start;
        start = cpu_seconds();
        partner->library_pass();
        const double library_seconds = std::max(cpu_seconds() - start, 1e-9);
        const int repeats = std::max(1, int(baseline_seconds / (4 * library_seconds)));
        const int rounds = std::clamp(int(2.0 / std::max(baseline_seconds, 1e-9)), 5, std::max(5, max_rounds));
        r.paired = alternate(
            rounds, [&] { r.baseline_pass(); }, [&] { for (int k = 0; k < repeats; ++k) partner->library_pass(); },
            (double(repeats) * double(partner->points)) / double(r.baseline_points));
    }
}

/// The same for the curves: a curve refilled in place against single points over
/// the same F̄, alternating, about a second of CPU per row (5 rounds at least).
void measure_paired_curves(int max_rounds) {
    if (max_rounds <= 0) return;
    for (auto& c : curve_rows) {
        const double start = cpu_seconds();
        c.single_points_pass();
        const double single_seconds = cpu_seconds() - start;
        const int rounds = std::clamp(int(1.0 / std::max(single_seconds, 1e-9)), 5, std::max(5, max_rounds));
        c.paired = alternate(rounds, c.reused_curve_pass, c.single_points_pass, 1.0);
    }
}

void print_table(const table_reporter& reporter) {
    std::printf("\n| scene | tol | ns/point | error | evaluations | baseline ns/point | baseline error | speed-up |"
                " speed-up at ≤ baseline error | paired, at ≤ baseline error (quartiles; rounds) |\n");
    std::printf("|---|---|---|---|---|---|---|---|---|---|\n");
    for (const auto& r : rows) {
        const row* partner = equal_error_partner(r);
        char equal[32] = "none";
        if (partner) std::snprintf(equal, sizeof equal, "%.0f×", r.baseline_ns / partner->ns);
        char paired[96] = "none";
        if (r.paired.median == r.paired.median)
            std::snprintf(paired, sizeof paired, "%.0f× (%.0f–%.0f; %d)%s%s", r.paired.median, r.paired.lower,
                          r.paired.upper, r.paired.rounds, partner == &r ? "" : " at tol ",
                          partner == &r ? "" : r.paired_partner.c_str());
        std::printf("| %s | %.0e | %.4g | %.1e | %.1f | %.4g | %.1e%s | %.0f× | %s | %s |\n", r.scene.c_str(), r.tolerance, r.ns,
                    r.error, r.evaluations, r.baseline_ns, r.baseline_error,
                    r.baseline_failures ? " (GSL error status)" : "", r.baseline_ns / r.ns, equal, paired);
    }
    std::printf("\n| scene | curve points | curve ns/point | reused curve ns/point | single points ns/point (tol 1e-12) |"
                " ratio | reused ratio | paired reused/single, same F̄, results kept (quartiles; rounds) |\n");
    std::printf("|---|---|---|---|---|---|---|---|\n");
    for (const auto& c : curve_rows) {
        auto find = [&](const std::string& key) {
            auto it = reporter.ns_per_point.find(key);
            return it == reporter.ns_per_point.end() ? std::nan("") : it->second;
        };
        const double curve_ns = find(c.scene + "/curve"), reused_ns = find(c.scene + "/curve_reused");
        double single = std::nan("");
        for (const auto& r : rows)
            if (r.scene == c.scene && r.tolerance == 1e-12) single = r.ns;
        std::printf("| %s | %ld | %.4g | %.4g | %.4g | %.2f | %.2f | %.2f (%.2f–%.2f; %d) |\n", c.scene.c_str(), c.points,
                    curve_ns, reused_ns, single, curve_ns / single, reused_ns / single, c.paired.median,
                    c.paired.lower, c.paired.upper, c.paired.rounds);
    }
}

/// The interpolated curves against the baseline's single points: at the same
/// tolerance, and at equal or better error (the cheapest interpolated row of the
/// scene whose error is no larger than the baseline's).
void print_interpolated_table() {
    std::printf("\n| scene | tol | curve points | ns/point | error | evaluations/point | baseline ns/point | baseline error |"
                " speed-up | speed-up at ≤ baseline error |\n");
    std::printf("|---|---|---|---|---|---|---|---|---|---|\n");
    for (const auto& c : interpolated_rows) {
        const row* single = nullptr;
        for (const auto& r : rows)
            if (r.scene == c.scene && r.tolerance == c.tolerance) single = &r;
        if (!single) continue;
        const interpolated_row* partner = nullptr;
        for (const auto& other : interpolated_rows)
            if (other.scene == c.scene && other.error <= single->baseline_error && (!partner || other.ns < partner->ns)) partner = &other;
        char equal[48] = "none";
        if (partner == &c)
            std::snprintf(equal, sizeof equal, "%.0f×", single->baseline_ns / c.ns);
        else if (partner)
            std::snprintf(equal, sizeof equal, "%.0f× at tol %.0e", single->baseline_ns / partner->ns, partner->tolerance);
        std::printf("| %s | %.0e | %ld | %.4g | %.1e | %.3f | %.4g | %.1e | %.0f× | %s |\n", c.scene.c_str(), c.tolerance, c.points,
                    c.ns, c.error, c.evaluations, single->baseline_ns, single->baseline_error, single->baseline_ns / c.ns, equal);
    }
}

settings parse_own_flags(int& argc, char** argv) {
    settings s;
    int kept = 1;
    for (int k = 1; k < argc; ++k) {
        const std::string a = argv[k];
        auto value = [&](const char* flag) -> const char* {
            const std::string prefix = std::string(flag) + "=";
            return a.rfind(prefix, 0) == 0 ? argv[k] + prefix.size() : nullptr;
        };
        if (const char* v = value("--references")) s.references = v;
        else if (const char* v = value("--points")) s.points = std::atoi(v);
        else if (const char* v = value("--baseline-points")) s.baseline_points = std::atoi(v);
        else if (const char* v = value("--slow-baseline-points")) s.slow_baseline_points = std::atoi(v);
        else if (const char* v = value("--repetitions")) s.repetitions = std::atoi(v);
        else if (const char* v = value("--curve-points")) s.curve_points = std::atol(v);
        else if (const char* v = value("--paired-rounds")) s.paired_rounds = std::atoi(v);
        else argv[kept++] = argv[k];
    }
    argc = kept;
    return s;
}

template <class Scene>
auto reference_of(Scene (*make)(), const char* tolerance) {
    return [make, tolerance](const reference_real& fbar) {
        crushprob::evaluation_options<reference_real> o;
        o.relative_tolerance = reference_real(tolerance);
        // The generic composition, not a scene's closed form (Eqs. 7, 8): the
        // reference is then an algorithm independent of the one timed.
        return crushprob::detail::crush_probability_generic(make(), fbar, o.relative_tolerance).log_value;
    };
}

}  // namespace

int main(int argc, char** argv) {
    const settings s = parse_own_flags(argc, argv);
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
    gsl_set_error_handler_off();  // a failed GSL call is counted, not fatal
    reference_cache cache(s.references);

    auto eq7_reference = reference_of(&eq7_scene<reference_real>, "1e-30");
    auto eq1_baseline = [](gsl_nest& nest, double f) { return baseline_power_law(nest, eq1_pdf, f); };
    add_case("eq7", "eq7", eq7_scene<double>(), 300, eq7_reference, eq1_baseline, s.baseline_points, cache, s);

    // The user normalises Eq. 1 once, outside the timed loop, by its mass.
    const double log_mass = eq1<double>().log_survival(0);
    add_case("eq7_normalised", "eq7_normalised", eq7_normalised_scene<double>(), 300,
             reference_of(&eq7_normalised_scene<reference_real>, "1e-30"),
             [log_mass](gsl_nest& nest, double f) {
                 return baseline_power_law(nest, [log_mass](double x) { return std::exp(std::log(eq1_pdf(x)) - log_mass); }, f);
             },
             s.baseline_points, cache, s);

    add_case("eq8", "eq8", eq8_scene<double>(), 80, reference_of(&eq8_scene<reference_real>, "1e-30"),
             [](gsl_nest& nest, double f) {
                 return baseline_power_law(nest, [](double x) { return 247 * std::exp(-3.77 * x); }, f);
             },
             s.baseline_points, cache, s);

    add_case("eq15", "eq15", eq15_scene<double>(), 300, reference_of(&eq15_scene<reference_real>, "1e-30"), baseline_eq15,
             s.baseline_points, cache, s);

    add_case("eq13_weibull", "eq13_weibull", eq13_scene<double>(), 300, reference_of(&eq13_scene<reference_real>, "1e-18"),
             baseline_eq13, s.slow_baseline_points, cache, s);

    add_case("callables", "eq7", callable_scene(), 300, eq7_reference, eq1_baseline, s.baseline_points, cache, s);

    add_curve("eq7", eq7_scene<double>(), 300, s.curve_points);
    add_curve("eq8", eq8_scene<double>(), 80, s.curve_points);
    add_curve("eq15", eq15_scene<double>(), 300, s.curve_points);
    add_curve("eq13_weibull", eq13_scene<double>(), 300, s.curve_points / 10);
    add_curve("callables", callable_scene(), 300, s.curve_points);

    add_interpolated_curve("eq7", "eq7", eq7_scene<double>(), 300, eq7_reference, s.curve_points, cache);
    add_interpolated_curve("eq7_normalised", "eq7_normalised", eq7_normalised_scene<double>(), 300,
                           reference_of(&eq7_normalised_scene<reference_real>, "1e-30"), s.curve_points, cache);
    add_interpolated_curve("eq8", "eq8", eq8_scene<double>(), 80, reference_of(&eq8_scene<reference_real>, "1e-30"), s.curve_points, cache);
    add_interpolated_curve("eq15", "eq15", eq15_scene<double>(), 300, reference_of(&eq15_scene<reference_real>, "1e-30"), s.curve_points,
                           cache);
    add_interpolated_curve("eq13_weibull", "eq13_weibull", eq13_scene<double>(), 300, reference_of(&eq13_scene<reference_real>, "1e-18"),
                           s.curve_points, cache);
    add_interpolated_curve("callables", "eq7", callable_scene(), 300, eq7_reference, s.curve_points, cache);

    table_reporter reporter;
    benchmark::RunSpecifiedBenchmarks(&reporter);
    take_medians(reporter);
    measure_paired(s.paired_rounds);
    measure_paired_curves(s.paired_rounds);
    print_table(reporter);
    print_interpolated_table();
    benchmark::Shutdown();
    return 0;
}
