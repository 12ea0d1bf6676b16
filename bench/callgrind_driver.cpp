// Driver of bench/callgrind_compare.sh: P(F̄) of one scene over 30 F̄ from 10 to
// 300 N, `passes` times, at the given tolerance, for counting instructions.
//   callgrind_driver none|eq7|eq8|eq15|eq13|call TOLERANCE PASSES
// "none" builds the scenes and evaluates nothing. callgrind_compare.sh counts the
// steady state, the difference of two pass counts.
// The paper's models are typed out here rather than taken from paper.hpp:
// callgrind_compare.sh compiles this file against the headers of older commits.

#include <crushprob/force/callable.hpp>
#include <crushprob/force/exponential_tail.hpp>
#include <crushprob/force/power_exponential.hpp>
#include <crushprob/force/two_regime.hpp>
#include <crushprob/probability.hpp>
#include <crushprob/size/uniform_radius.hpp>
#include <crushprob/strength/callable.hpp>
#include <crushprob/strength/characteristic_stress.hpp>
#include <crushprob/strength/power_law.hpp>
#include <crushprob/strength/weibull_characteristic_stress.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace {

// Not inlined into main, which holds every scene: otherwise g++'s inlining of
// one scene's path depends on the size of the others' (a change to Eq. 13's
// loops moved Eq. 7 by 3 %).
template <class Scene>
[[gnu::noinline]] double run(const Scene& scene, double tolerance, int passes) {
    crushprob::evaluation_options<double> options;
    options.relative_tolerance = tolerance;
    double sum = 0;
    for (int p = 0; p < passes; ++p)
        for (int k = 0; k < 30; ++k) sum += crush_probability(scene, 10 + 290.0 * k / 29, options).log_value;
    return sum;
}

}  // namespace

int main(int argc, char** argv) {
    if (argc != 4) return 2;
    const std::string which = argv[1];
    const double tolerance = std::atof(argv[2]);
    const int passes = std::atoi(argv[3]);
    const auto eq3 = crushprob::power_law_strength<double>(0.0395, -0.5, 160, 640);
    const auto eq11 = crushprob::two_regime_force<double>(0.74, 0.40, 0.34, 20.3, -4.67, -41.6, 0.9);
    const auto radii = crushprob::uniform_radius<double>(1e-3, 2e-3);
    auto force = crushprob::make_callable_force<double>([](double f) { return std::exp(53 * std::log(f + 2.6) - 15 * f - 54); });
    auto strength = crushprob::make_callable_strength<double>([](double phi) { return 0.0395 / std::sqrt(phi); },
                                                              [](double phi) { return 0.079 * (std::sqrt(phi) - std::sqrt(160.0)); },
                                                              160.0, 640.0);
    double sum = 0;
    if (which == "eq7") sum = run(crushprob::make_scene(crushprob::power_exponential_force<double>(2.6, 53, 15, 54), eq3), tolerance, passes);
    if (which == "eq8") sum = run(crushprob::make_scene(crushprob::exponential_tail_force<double>(247, 3.77, 2), eq3), tolerance, passes);
    if (which == "eq15")
        sum = run(crushprob::make_scene(eq11, crushprob::characteristic_stress_strength<double>(40e6), radii), tolerance, passes);
    if (which == "eq13")
        sum = run(crushprob::make_scene(eq11, crushprob::weibull_characteristic_stress_strength<double>(3, 40e6, 1.5e-3), radii),
                  tolerance, passes);
    if (which == "call") sum = run(crushprob::make_scene(force, strength), tolerance, passes);
    std::printf("%.17g\n", sum);
    return 0;
}
