// How the Kronrod orders of Eq. 13's shared-node path were chosen: for each
// tolerance band, candidate orders (below the break, shared nodes, size
// integral) on the benchmark's 30 points of the paper's scene (F̄ = 10 … 300 N),
// with evaluations per point, the largest error against the benchmark's
// 50-digit references, the largest estimate and the largest error/estimate.
//   cmake --build --preset release --target crushprob_bench eq13_kronrod_orders
//   (cd build/release/bench && ./crushprob_bench >/dev/null && ./eq13_kronrod_orders crushprob_bench_references.txt)
// (the references file is written by a run of crushprob_bench).

#include <crushprob/probability.hpp>
#include <crushprob/size/uniform_radius.hpp>
#include <crushprob/strength/weibull_characteristic_stress.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <string>

namespace {

using namespace crushprob;

auto paper_scene() {
    return make_scene(two_regime_force<double>(0.74, 0.40, 0.34, 20.3, -4.67, -41.6, 0.9),
                      weibull_characteristic_stress_strength<double>(3, 40e6, 1.5e-3),
                      uniform_radius<double>(1e-3, 2e-3));
}

/// ln P at each F̄ of the benchmark's Eq. 13 case.
std::map<double, double> read_references(const char* path) {
    std::map<double, double> references;
    std::ifstream in(path);
    const std::string prefix = "eq13_weibull@";
    std::string key, value;
    while (in >> key >> value)
        if (key.rfind(prefix, 0) == 0)
            references[std::strtod(key.c_str() + prefix.size(), nullptr)] = std::strtod(value.c_str(), nullptr);
    return references;
}

template <unsigned Below, unsigned Shared, unsigned Size>
void run(const std::map<double, double>& references, double tolerance) {
    const auto scene = paper_scene();
    const detail::size_at<uniform_radius<double>, double> size(scene.size);
    detail::index_cuts<double> cuts;
    for (const double& b : scene.size.break_points()) cuts.push(b);
    cuts.sort_unique();
    double worst_error = 0, worst_estimate = 0, worst_ratio = 0;
    std::size_t evaluations = 0;
    for (const auto& [mean_force, log_value] : references) {
        probability_result<double> result;
        std::size_t spent = 0;
        if (!detail::shared_tail_probability<Below, Shared, Size>(scene, size, cuts, mean_force, tolerance, result,
                                                                   spent)) {
            std::printf("  %u/%u/%u: the path declined F = %g\n", Below, Shared, Size, mean_force);
            continue;
        }
        const double error = std::abs(result.log_value - log_value);
        worst_error = std::max(worst_error, error);
        worst_estimate = std::max(worst_estimate, result.rel_error);
        worst_ratio = std::max(worst_ratio, error / result.rel_error);
        evaluations += result.evaluations;
    }
    std::printf("  tol %-7g %2u/%2u/%2u  evaluations/point %6.0f  error %.1e  estimate %.1e  error/estimate %.3f\n",
                tolerance, Below, Shared, Size, double(evaluations) / double(references.size()), worst_error,
                worst_estimate, worst_ratio);
}

}  // namespace

int main(int argc, char** argv) {
    if (argc != 2) {
        std::fprintf(stderr, "usage: %s crushprob_bench_references.txt\n", argv[0]);
        return 2;
    }
    // The single points' grid of the benchmark, 10 + 290 k/29 N; the file also
    // holds the interpolated curve's points.
    const auto all = read_references(argv[1]);
    std::map<double, double> references;
    for (int k = 0; k < 30; ++k) {
        const double mean_force = 10 + 290.0 * k / 29;
        const auto found = all.find(mean_force);
        if (found == all.end()) {
            std::fprintf(stderr, "%s: no Eq. 13 reference at F = %.17g\n", argv[1], mean_force);
            return 1;
        }
        references.insert(*found);
    }
    std::printf("tolerance >= 4e-5 (inner share >= 1e-5)\n");
    for (double tol : {1e-4, 4e-5}) {
        run<15, 15, 15>(references, tol);
        run<15, 15, 11>(references, tol);
        run<15, 13, 11>(references, tol);
    }
    std::printf("4e-7 <= tolerance < 4e-5\n");
    for (double tol : {1e-5, 1e-6, 4e-7}) {
        run<21, 15, 15>(references, tol);
        run<21, 17, 13>(references, tol);
        run<21, 17, 11>(references, tol);
    }
    std::printf("1e-9 <= tolerance < 4e-7\n");
    for (double tol : {3e-7, 1e-7, 1e-8, 1e-9}) {
        run<31, 31, 17>(references, tol);
        run<27, 27, 17>(references, tol);
        run<27, 27, 15>(references, tol);
        run<27, 25, 15>(references, tol);
    }
    std::printf("1e-11 <= tolerance < 1e-9\n");
    for (double tol : {5e-10, 1e-10, 1e-11}) {
        run<31, 31, 21>(references, tol);
        run<31, 31, 19>(references, tol);
        run<31, 31, 17>(references, tol);
        run<27, 27, 17>(references, tol);
        run<27, 31, 17>(references, tol);
    }
    std::printf("1e-13 <= tolerance < 1e-11\n");
    for (double tol : {3e-12, 1e-12}) {
        run<31, 31, 21>(references, tol);
        run<31, 31, 19>(references, tol);
        run<31, 31, 17>(references, tol);
    }
    return 0;
}
