// crushprob: the command-line face of the library.
//   crushprob curve SCENE.json --fbar 10,20,80 [--tol 1e-12] [--interpolate]
//   crushprob curve SCENE.json --fbar-range 10:300:100 [--tol 1e-12] [--interpolate]
// prints CSV: F_mean,P,log10_P,abs_error,evaluations,valid
//   crushprob bench SCENE.json --fbar-range 10:300:100000 [--tol 1e-12] [--interpolate]
// times P over the grid and prints ns per point and evaluations per point.
// --interpolate fills the points by crush_probability_curve_interpolated
// (docs/theory.md § 8) instead of one evaluation each.

#include <crushprob/io/scene_file.hpp>

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <ctime>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

namespace {

struct range_spec {
    double first = 0, last = 0;
    long count = 0;
};

// "A:B:N": N points from A to B inclusive, evenly spaced.
range_spec parse_range(const std::string& text) {
    range_spec r;
    char c1 = 0, c2 = 0;
    std::istringstream in(text);
    if (!(in >> r.first >> c1 >> r.last >> c2 >> r.count) || c1 != ':' || c2 != ':' || !in.eof())
        throw crushprob::invalid_parameter("crushprob: --fbar-range must be FIRST:LAST:COUNT, got '" + text + "'");
    if (r.count < 1)
        throw crushprob::invalid_parameter("crushprob: --fbar-range COUNT must be at least 1, got " + std::to_string(r.count));
    return r;
}

std::vector<double> range_points(const range_spec& r) {
    std::vector<double> points(static_cast<std::size_t>(r.count));
    for (long k = 0; k < r.count; ++k)
        points[static_cast<std::size_t>(k)] = r.count == 1 ? r.first : r.first + (r.last - r.first) * double(k) / double(r.count - 1);
    return points;
}

/// Times passes of P over `fbar` and prints their median cost per point. CPU time
/// of the process, not wall time, so that other jobs on the machine count less;
/// as many passes (up to 5) as fit in about two seconds after the first.
void run_bench(const crushprob::io::scene_description& scene, const std::vector<double>& fbar,
               const crushprob::evaluation_options<double>& options, const std::string& path, bool interpolate) {
    std::size_t evaluations = 0, invalid = 0;
    double worst_error = 0;
    std::vector<double> seconds;
    const Eigen::ArrayXd grid = Eigen::Map<const Eigen::ArrayXd>(fbar.data(), Eigen::Index(fbar.size()));
    crushprob::probability_curve<double> curve;
    auto pass = [&](bool record) {
        double sink = 0;
        const std::clock_t start = std::clock();
        if (interpolate) {
            crushprob::io::crush_probability_curve_interpolated(scene, grid, curve, options);
            sink += curve.log_value.sum();
        } else {
            for (double f : fbar) {
                const auto r = crushprob::io::crush_probability(scene, f, options);
                sink += r.log_value;
                if (record) {
                    evaluations += r.evaluations;
                    invalid += !r.valid;
                    worst_error = std::max(worst_error, r.rel_error);
                }
            }
        }
        seconds.push_back(double(std::clock() - start) / CLOCKS_PER_SEC);
        if (record && interpolate)
            for (Eigen::Index k = 0; k < grid.size(); ++k) {
                evaluations += curve.evaluations[std::size_t(k)];
                invalid += !curve.valid[std::size_t(k)];
                worst_error = std::max(worst_error, curve.rel_error[k]);
            }
        return sink;
    };
    double sink = pass(true);
    const int more = seconds[0] > 0 ? int(std::min(4.0, 2.0 / seconds[0])) : 4;
    for (int k = 0; k < more; ++k) sink += pass(false);
    std::sort(seconds.begin(), seconds.end());
    const double median = seconds[seconds.size() / 2];
    const double n = double(fbar.size());
    std::printf("scene: %s\npoints: %zu (F_mean %g to %g N)\ntolerance: %g\ninterpolated: %s\n", path.c_str(), fbar.size(),
                fbar.front(), fbar.back(), options.relative_tolerance, interpolate ? "yes" : "no");
    std::printf("ns_per_point: %.1f (median of %zu passes, CPU time)\n", median * 1e9 / n, seconds.size());
    std::printf("evaluations_per_point: %.4g\n", double(evaluations) / n);
    std::printf("largest_estimated_rel_error: %.3g\ninvalid_points: %zu\n", worst_error, invalid);
    if (!std::isfinite(sink)) std::printf("note: some ln P are not finite\n");
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"crushprob: probability that a grain crushes, from force, strength and size statistics"};
    app.require_subcommand(1);

    std::string scene_path;
    std::vector<double> fbar;
    std::string fbar_range;
    double tolerance = 1e-12;
    auto* curve = app.add_subcommand("curve", "P(F_mean) of a scene at each mean maximum force, as CSV");
    curve->add_option("scene", scene_path, "scene file (JSON)")->required();
    auto* list = curve->add_option("--fbar", fbar, "mean maximum forces F_mean [N], comma separated")->delimiter(',');
    auto* range = curve->add_option("--fbar-range", fbar_range, "FIRST:LAST:COUNT evenly spaced F_mean [N]");
    list->excludes(range);
    curve->add_option("--tol", tolerance, "requested relative tolerance of P")->capture_default_str();
    bool interpolate = false;
    const char* interpolate_help = "interpolate ln P in ln F_mean between Chebyshev nodes where the points repay it";
    curve->add_flag("--interpolate", interpolate, interpolate_help);

    auto* bench = app.add_subcommand("bench", "time P(F_mean) of a scene: ns and model evaluations per point");
    bench->add_option("scene", scene_path, "scene file (JSON)")->required();
    bench->add_option("--fbar-range", fbar_range, "FIRST:LAST:COUNT evenly spaced F_mean [N]")->required();
    bench->add_option("--tol", tolerance, "requested relative tolerance of P")->capture_default_str();
    bench->add_flag("--interpolate", interpolate, interpolate_help);

    CLI11_PARSE(app, argc, argv);
    try {
        if (!fbar_range.empty()) fbar = range_points(parse_range(fbar_range));
        if (fbar.empty()) throw crushprob::invalid_parameter("crushprob: give --fbar or --fbar-range");
        const auto scene = crushprob::io::read_scene_file(scene_path);
        crushprob::evaluation_options<double> options;
        options.relative_tolerance = tolerance;
        if (bench->parsed()) {
            run_bench(scene, fbar, options, scene_path, interpolate);
            return 0;
        }
        std::printf("F_mean,P,log10_P,abs_error,evaluations,valid\n");
        auto print = [](double f, double value, double log_value, double abs_error, std::size_t evaluations, bool valid) {
            std::printf("%.17g,%.17g,%.17g,%.17g,%zu,%s\n", f, value, log_value / std::log(10.0), abs_error, evaluations,
                        valid ? "true" : "false");
        };
        if (interpolate) {
            const Eigen::ArrayXd grid = Eigen::Map<const Eigen::ArrayXd>(fbar.data(), Eigen::Index(fbar.size()));
            crushprob::probability_curve<double> c;
            crushprob::io::crush_probability_curve_interpolated(scene, grid, c, options);
            for (Eigen::Index k = 0; k < grid.size(); ++k)
                print(grid[k], c.value[k], c.log_value[k], c.abs_error[k], c.evaluations[std::size_t(k)], c.valid[std::size_t(k)]);
        } else {
            for (double f : fbar) {
                const auto r = crushprob::io::crush_probability(scene, f, options);
                print(f, r.value, r.log_value, r.abs_error, r.evaluations, r.valid);
            }
        }
    } catch (const std::exception& error) {
        std::fprintf(stderr, "%s\n", error.what());
        return 2;
    }
    return 0;
}
