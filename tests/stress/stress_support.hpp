#ifndef CRUSHPROB_STRESS_SUPPORT_HPP
#define CRUSHPROB_STRESS_SUPPORT_HPP

// Random scenes far from the paper's constants, built identically in double and
// in the 50-digit reference type, and the error measures the stress suites judge
// double by.
//
// Parameters are drawn as doubles and converted exactly, so both instantiations
// describe the same mathematical scene and every difference is the double
// evaluation's error. The generator is a fixed-seed 64-bit Mersenne twister with
// its own mapping to [0, 1) (std::uniform_real_distribution is not specified
// bit for bit), so a case number names the same scene on every platform.

#include <crushprob/force/exponential_tail.hpp>
#include <crushprob/force/power_exponential.hpp>
#include <crushprob/force/two_regime.hpp>
#include <crushprob/probability.hpp>
#include <crushprob/size/uniform_radius.hpp>
#include <crushprob/strength/characteristic_stress.hpp>
#include <crushprob/strength/power_law.hpp>
#include <crushprob/strength/weibull.hpp>
#include <crushprob/strength/weibull_characteristic_stress.hpp>

#include <crushprob_test_support.hpp>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

namespace crushprob_stress {

using crushprob_test::reference_real;

class rng {
public:
    explicit rng(std::uint64_t seed) : engine_(seed) {}
    /// Uniform on [0, 1) from the top 53 bits.
    double unit() { return static_cast<double>(engine_() >> 11) * 0x1p-53; }
    double uniform(double lo, double hi) { return lo + (hi - lo) * unit(); }
    double log_uniform(double lo, double hi) { return std::exp(uniform(std::log(lo), std::log(hi))); }

private:
    std::mt19937_64 engine_;
};

/// The parameter ranges of issue 7.
struct power_exponential_params { double a, b, c, d; };
struct exponential_tail_params { double alpha, beta, f_min; };
struct power_law_params { double k, exponent, min, max; };
struct weibull_params { double shape, scale; };

/// The d that normalises Eq. 1 of these a, b, c, computed at 50 digits so that
/// both types get the same d.
inline double normalising_d(const power_exponential_params& p) {
    const crushprob::power_exponential_force<reference_real> unnormalised{p.a, p.b, p.c, 0};
    return static_cast<double>(unnormalised.log_survival(reference_real(0)));
}

inline power_exponential_params draw_power_exponential(rng& g) {
    power_exponential_params p{};
    p.a = g.uniform(0, 10);
    p.b = g.uniform(0, 2000);
    p.c = g.log_uniform(0.1, 100);
    p.d = normalising_d(p);
    return p;
}

inline exponential_tail_params draw_exponential_tail(rng& g) {
    exponential_tail_params p{};
    p.beta = g.log_uniform(0.1, 50);
    p.f_min = g.uniform(0, 3);
    // Tail mass between 0.01 and 1 over [f_min, ∞).
    p.alpha = p.beta * std::exp(p.beta * p.f_min) * g.log_uniform(0.01, 1);
    return p;
}

/// Exponents over [−3, −0.99]; a third in (−1, −0.99], the closed-form Eq. 8 path
/// with an incomplete-gamma order s = n + 1 in (0, 0.01].
inline power_law_params draw_power_law(rng& g) {
    power_law_params p{};
    const bool closed_form = g.unit() < 1.0 / 3;
    p.exponent = closed_form ? g.uniform(-0.99999, -0.99) : g.uniform(-3, -0.99);
    p.min = g.log_uniform(1, 1000);
    p.max = p.min * g.log_uniform(1.001, 100);
    p.k = g.log_uniform(1e-3, 1e3);
    return p;
}

inline weibull_params draw_weibull(rng& g) {
    return {g.uniform(0.5, 50), g.log_uniform(1, 1000)};
}

template <class Real>
crushprob::power_exponential_force<Real> make(const power_exponential_params& p) {
    return {Real(p.a), Real(p.b), Real(p.c), Real(p.d)};
}
template <class Real>
crushprob::exponential_tail_force<Real> make(const exponential_tail_params& p) {
    return {Real(p.alpha), Real(p.beta), Real(p.f_min)};
}
template <class Real>
crushprob::power_law_strength<Real> make(const power_law_params& p) {
    return {Real(p.k), Real(p.exponent), Real(p.min), Real(p.max)};
}
template <class Real>
crushprob::weibull_strength<Real> make(const weibull_params& p) {
    return {Real(p.shape), Real(p.scale)};
}

inline std::string describe(const power_exponential_params& p) {
    std::ostringstream s;
    s.precision(17);
    s << "power_exponential(a=" << p.a << ", b=" << p.b << ", c=" << p.c << ", d=" << p.d << ")";
    return s.str();
}
inline std::string describe(const exponential_tail_params& p) {
    std::ostringstream s;
    s.precision(17);
    s << "exponential_tail(alpha=" << p.alpha << ", beta=" << p.beta << ", f_min=" << p.f_min << ")";
    return s.str();
}
inline std::string describe(const power_law_params& p) {
    std::ostringstream s;
    s.precision(17);
    s << "power_law(k=" << p.k << ", exponent=" << p.exponent << ", min=" << p.min << ", max=" << p.max << ")";
    return s.str();
}
inline std::string describe(const weibull_params& p) {
    std::ostringstream s;
    s.precision(17);
    s << "weibull(shape=" << p.shape << ", scale=" << p.scale << ")";
    return s.str();
}

/// Whether P itself is a double worth comparing: above 1e-300 and below overflow
/// (a P above one is flagged invalid, not clamped, so it can overflow too).
inline bool representable(const reference_real& log_p) {
    return log_p > std::log(1e-300) && log_p < std::log(std::numeric_limits<double>::max());
}

/// The acceptance measure: |ΔP|/P where the reference P is a normal
/// double above 1e-300, else |Δ ln P| / |ln P|.
inline double acceptance_error(const crushprob::probability_result<double>& r,
                               const crushprob::probability_result<reference_real>& ref) {
    if (representable(ref.log_value)) return crushprob_test::relative_difference(r.value, ref.value);
    return std::abs(static_cast<double>((reference_real(r.log_value) - ref.log_value) / ref.log_value));
}

/// The relative error of P, which is what rel_error estimates: |ΔP|/P above
/// 1e-300, |Δ ln P| (to first order the same quantity) below.
inline double true_relative_error(const crushprob::probability_result<double>& r,
                                  const crushprob::probability_result<reference_real>& ref) {
    if (representable(ref.log_value)) return crushprob_test::relative_difference(r.value, ref.value);
    return std::abs(static_cast<double>(reference_real(r.log_value) - ref.log_value));
}

/// 50-digit P at 1e-17: three orders below the tightest tolerance the tests
/// judge (1e-14), and far cheaper than 1e-30.
inline crushprob::evaluation_options<reference_real> reference_options(double tolerance = 1e-17) {
    crushprob::evaluation_options<reference_real> o;
    o.relative_tolerance = reference_real(tolerance);
    return o;
}

/// 50-digit results kept for the whole run: the sweep, the property tests and
/// the coverage count ask for many of the same (scene, F̄) pairs.
template <class Scene>
const crushprob::probability_result<reference_real>& cached_reference(const std::string& key, const Scene& scene,
                                                                       double mean_force, double tolerance = 1e-17) {
    static std::map<std::pair<std::string, double>, crushprob::probability_result<reference_real>> cache;
    const auto id = std::make_pair(key, mean_force);
    auto it = cache.find(id);
    if (it == cache.end())
        it = cache.emplace(id, crushprob::crush_probability(scene, reference_real(mean_force), reference_options(tolerance)))
                 .first;
    return it->second;
}

/// Mean forces for one scene: two anywhere in [1e-3, 1e6] N and one where the
/// weakest grain sits at f = Φ_lo/F̄ between 0.3 and 30, where P turns over.
inline std::vector<double> draw_mean_forces(rng& g, double weakest) {
    std::vector<double> out{g.log_uniform(1e-3, 1e6), g.log_uniform(1e-3, 1e6)};
    double f = weakest / g.log_uniform(0.3, 30);
    if (f < 1e-3) f = 1e-3;
    if (f > 1e6) f = 1e6;
    out.push_back(f);
    return out;
}

}  // namespace crushprob_stress

#endif
