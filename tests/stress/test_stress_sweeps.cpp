// Parameter sweeps far from the paper's constants (issue 7): hundreds of random
// scenes, each evaluated in double at the default tolerance and compared with
// the 50-digit instantiation of the same scene, and the property tests that
// reuse those references (monotonicity, tolerance, error-estimate coverage).
//
// One process runs every test (CMake registers the binary as one CTest test),
// so the 50-digit references are computed once per (scene, F̄).

#include "stress_support.hpp"

#include <algorithm>
#include <iterator>
#include <chrono>
#include <cstdlib>
#include <functional>
#include <iostream>

using namespace crushprob_stress;
using crushprob::probability_result;

namespace {

constexpr std::uint64_t seed = 20260707;

/// CRUSHPROB_STRESS_VERBOSE=1 prints every case and the cost of its reference.
bool verbose() {
    static const bool on = std::getenv("CRUSHPROB_STRESS_VERBOSE") != nullptr;
    return on;
}

/// A scene of one family, type-erased so that the tests can loop over all families.
struct scene_case {
    std::string family;
    std::string key;  // family and number: the reference cache key
    std::string description;
    std::vector<double> mean_forces;
    double mass;  // an upper bound of P: the strength mass times the largest force mass
    std::function<probability_result<double>(double, double)> evaluate;       // (F̄, tolerance)
    std::function<const probability_result<reference_real>&(double)> reference;  // (F̄)
};

template <class MakeScene>
scene_case make_case(const std::string& family, int number, std::string description, MakeScene make_scene,
                     std::vector<double> mean_forces, double mass, double reference_tolerance = 1e-17) {
    scene_case c;
    c.family = family;
    c.key = family + "#" + std::to_string(number);
    c.description = std::move(description);
    c.mean_forces = std::move(mean_forces);
    c.mass = mass;
    const auto sc = make_scene(0.0);
    const auto ref_sc = make_scene(reference_real(0));
    c.evaluate = [sc](double f, double tolerance) {
        crushprob::evaluation_options<double> o;
        o.relative_tolerance = tolerance;
        return crushprob::crush_probability(sc, f, o);
    };
    const std::string key = c.key;
    c.reference = [ref_sc, key, reference_tolerance](double f) -> const probability_result<reference_real>& {
        return cached_reference(key, ref_sc, f, reference_tolerance);
    };
    return c;
}

struct two_regime_params { double A1, mu, sigma, A2, B2, theta_deg, u_break; };

two_regime_params draw_two_regime(rng& g) {
    return {g.uniform(0.3, 1.2), g.uniform(0.1, 0.7), g.uniform(0.15, 0.6), g.log_uniform(2, 60),
            g.uniform(-10, -1.5), g.uniform(-70, 20), g.uniform(0.5, 1.5)};
}
template <class Real>
crushprob::two_regime_force<Real> make_two_regime(const two_regime_params& p) {
    return {Real(p.A1), Real(p.mu), Real(p.sigma), Real(p.A2), Real(p.B2), Real(p.theta_deg), Real(p.u_break)};
}
std::string describe(const two_regime_params& p) {
    std::ostringstream s;
    s.precision(17);
    s << "two_regime(A1=" << p.A1 << ", mu=" << p.mu << ", sigma=" << p.sigma << ", A2=" << p.A2 << ", B2=" << p.B2
      << ", theta_deg=" << p.theta_deg << ", u_break=" << p.u_break << ")";
    return s.str();
}

/// sup over I of the conditional mass S(0 | I), sampled finely: P cannot exceed it
/// when k(I) is a probability density.
double conditional_mass_bound(const crushprob::two_regime_force<double>& force) {
    double best = 0;
    for (int k = 0; k <= 1024; ++k) best = std::max(best, force.mass(k / 1024.0));
    return best * (1 + 1e-9);
}

template <class ForceParams, class StrengthParams, class DrawForce, class DrawStrength>
std::vector<scene_case> size_independent_family(const std::string& family, std::uint64_t family_seed, int count,
                                                DrawForce draw_force, DrawStrength draw_strength) {
    rng g(family_seed);
    std::vector<scene_case> out;
    for (int n = 0; n < count; ++n) {
        const ForceParams force = draw_force(g);
        const StrengthParams strength = draw_strength(g);
        const auto strength_model = make<double>(strength);
        // The weakest grains set where P turns over; a Weibull has none, its scale stands in.
        const double weakest = strength_model.lower() > 0 ? strength_model.lower() : strength_model.quantile(0.01);
        const double mass = strength_model.mass() * make<double>(force).survival(0);
        out.push_back(make_case(
            family, n, describe(force) + " " + describe(strength),
            [force, strength](auto zero) {
                using Real = decltype(zero);
                return crushprob::make_scene(make<Real>(force), make<Real>(strength));
            },
            draw_mean_forces(g, weakest), mass));
    }
    return out;
}

// Case counts: a 50-digit Eq. 6 or Eq. 15 point costs ~0.1 s, an Eq. 13 one
// (nested) minutes, so the Eq. 13 scene runs only when CRUSHPROB_STRESS_EQ13 is
// set (the unit suite checks one Eq. 13 point against 50 digits every run).
constexpr int scenes_per_family = 30;
constexpr int eq15_scenes = 15;
int eq13_scenes() { return std::getenv("CRUSHPROB_STRESS_EQ13") ? 1 : 0; }
// Eq. 13 is judged only at the default tolerance: a 1e-15 reference suffices.
constexpr double eq13_reference_tolerance = 1e-15;

const std::vector<scene_case>& family(const std::string& name) {
    static std::map<std::string, std::vector<scene_case>> families;
    auto it = families.find(name);
    if (it != families.end()) return it->second;
    std::vector<scene_case> cases;
    if (name == "power_exp x power_law")
        cases = size_independent_family<power_exponential_params, power_law_params>(
            name, seed + 1, scenes_per_family, draw_power_exponential, draw_power_law);
    else if (name == "exp_tail x power_law")
        cases = size_independent_family<exponential_tail_params, power_law_params>(
            name, seed + 2, scenes_per_family, draw_exponential_tail, draw_power_law);
    else if (name == "power_exp x weibull")
        cases = size_independent_family<power_exponential_params, weibull_params>(
            name, seed + 3, scenes_per_family, draw_power_exponential, draw_weibull);
    else if (name == "exp_tail x weibull")
        cases = size_independent_family<exponential_tail_params, weibull_params>(
            name, seed + 4, scenes_per_family, draw_exponential_tail, draw_weibull);
    else if (name == "two_regime x char_stress") {
        rng g(seed + 5);
        for (int n = 0; n < eq15_scenes; ++n) {
            const auto force = draw_two_regime(g);
            const double sigma = g.log_uniform(1e6, 1e9);
            const double r_min = g.log_uniform(1e-4, 1e-2);
            const double r_max = r_min * g.log_uniform(1.05, 4);
            std::ostringstream d;
            d.precision(17);
            d << describe(force) << " characteristic_stress(sigma=" << sigma << ") uniform_radius(" << r_min << ", "
              << r_max << ")";
            cases.push_back(make_case(
                name, n, d.str(),
                [=](auto zero) {
                    using Real = decltype(zero);
                    return crushprob::make_scene(make_two_regime<Real>(force),
                                                 crushprob::characteristic_stress_strength<Real>(Real(sigma)),
                                                 crushprob::uniform_radius<Real>(Real(r_min), Real(r_max)));
                },
                draw_mean_forces(g, 4 * sigma * r_min * r_min), conditional_mass_bound(make_two_regime<double>(force))));
        }
    } else if (name == "two_regime x weibull_char") {
        rng g(seed + 6);
        for (int n = 0; n < eq13_scenes(); ++n) {
            const auto force = draw_two_regime(g);
            const double shape = g.uniform(0.5, 50);
            const double sigma0 = g.log_uniform(1e6, 1e9);
            const double r_min = g.log_uniform(1e-4, 1e-2);
            const double r_max = r_min * g.log_uniform(1.05, 4);
            const double r_ref = g.uniform(r_min, r_max);
            std::ostringstream d;
            d.precision(17);
            d << describe(force) << " weibull_characteristic_stress(shape=" << shape << ", sigma0=" << sigma0
              << ", R_ref=" << r_ref << ") uniform_radius(" << r_min << ", " << r_max << ")";
            cases.push_back(make_case(
                name, n, d.str(),
                [=](auto zero) {
                    using Real = decltype(zero);
                    return crushprob::make_scene(
                        make_two_regime<Real>(force),
                        crushprob::weibull_characteristic_stress_strength<Real>(Real(shape), Real(sigma0), Real(r_ref)),
                        crushprob::uniform_radius<Real>(Real(r_min), Real(r_max)));
                },
                std::vector<double>{4 * sigma0 * r_min * r_min / g.log_uniform(0.3, 30)},
                conditional_mass_bound(make_two_regime<double>(force)), eq13_reference_tolerance));
        }
    }
    return families.emplace(name, std::move(cases)).first->second;
}

const char* const family_names[] = {"power_exp x power_law", "exp_tail x power_law", "power_exp x weibull",
                                    "exp_tail x weibull", "two_regime x char_stress", "two_regime x weibull_char"};

std::string at(const scene_case& c, double f) {
    std::ostringstream s;
    s.precision(17);
    s << c.key << " " << c.description << " at F = " << f << " N";
    return s.str();
}

class Sweep : public ::testing::TestWithParam<const char*> {};

// Every invariant of issue 7 on every case of a family, at the default tolerance.
TEST_P(Sweep, DoubleMatchesFiftyDigitsAndStaysAProbability) {
    const auto& cases = family(GetParam());
    if (cases.empty() && std::string(GetParam()) == "two_regime x weibull_char")
        GTEST_SKIP() << "Eq. 13 costs minutes of nested 50-digit quadrature: set CRUSHPROB_STRESS_EQ13=1";
    ASSERT_FALSE(cases.empty());
    std::size_t n = 0;
    double worst = 0;
    std::string worst_where;
    for (const auto& c : cases) {
        for (double f : c.mean_forces) {
            const std::string where = at(c, f);
            probability_result<double> r;
            try {
                r = c.evaluate(f, 1e-12);
            } catch (const std::exception& e) {
                ADD_FAILURE() << where << " threw: " << e.what();
                continue;
            }
            const auto start = std::chrono::steady_clock::now();
            const auto& ref = c.reference(f);
            if (verbose())
                std::printf("[stress]   %s: ln P %.17g, 50 digits in %.3f s\n", where.c_str(),
                            static_cast<double>(ref.log_value),
                            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
            ASSERT_TRUE(boost::math::isfinite(ref.log_value)) << where << ": the 50-digit reference is not finite";
            EXPECT_FALSE(std::isnan(r.value) || std::isnan(r.log_value) || std::isnan(r.rel_error)) << where;
            EXPECT_TRUE(std::isfinite(r.value) && std::isfinite(r.log_value)) << where << ": P = " << r.value;
            EXPECT_GE(r.value, 0.0) << where;
            // The mass bound holds to the accuracy P is required to have.
            EXPECT_LE(r.value, c.mass * (1 + 1e-10)) << where << ": P above the scene's mass " << c.mass;
            const double error = acceptance_error(r, ref);
            EXPECT_LE(error, 1e-10) << where << ": P = " << r.value << ", ln P = " << r.log_value
                                    << ", 50-digit ln P = " << static_cast<double>(ref.log_value);
            ++n;
            if (error > worst) {
                worst = error;
                worst_where = where;
            }
        }
    }
    std::printf("[stress] sweep %-26s %4zu cases, worst error %.3g (%s)\n", GetParam(), n, worst, worst_where.c_str());
}

INSTANTIATE_TEST_SUITE_P(Families, Sweep, ::testing::ValuesIn(family_names), [](const auto& info) {
    std::string name = info.param;
    for (char& ch : name)
        if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
    return name;
});

}  // namespace

// --- Properties -----------------------------------------------------------

namespace {

/// Rounding of ln P in double: a few ulps of |ln P| (P's relative error where
/// ln P is large) and of P itself.
double rounding_floor(double log_p) { return 64 * std::numeric_limits<double>::epsilon() * (1 + std::abs(log_p)); }

/// How many scenes of each family the property tests revisit (the first ones:
/// their references are already cached when the sweep ran in the same process).
int property_scenes(const std::string& name) {
    if (name == "two_regime x weibull_char") return 0;  // its reference is too loose for 1e-14
    if (name == "two_regime x char_stress") return 6;
    return 10;
}

/// Tally of "estimate ≥ true error" over every case the tolerance test evaluates.
struct coverage_tally {
    std::size_t cases = 0, covered = 0, met_tolerance = 0, within_factor_1000 = 0;
    double worst_ratio = 0;
    std::string worst;
    /// estimate / true error of every evaluation with a non-zero true error: an
    /// estimate that covers by being uselessly large shows in the median.
    std::vector<double> overestimate;
};

double median(std::vector<double> v) {
    if (v.empty()) return std::nan("");
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 ? v[n / 2] : (v[n / 2 - 1] + v[n / 2]) / 2;
}

}  // namespace

// For each case, requesting 1e-4 … 1e-12: tightening the tolerance never makes
// the true error grow beyond both the previous error and the new tolerance, and
// the reported rel_error bounds the true error in at least 99 % of all evaluations.
TEST(Tolerance, TighterNeverWorseAndTheEstimateBoundsTheTrueError) {
    // Down to the default 1e-12, not below: ln S of these scenes carries terms of
    // |d| ~ 1e4 (b ln(f + a) against d), whose rounding, ε·1e4 ≈ 2e-12, is the
    // accuracy a double can attain, and below it the error is noise either way.
    const double tolerances[] = {1e-4, 1e-6, 1e-8, 1e-10, 1e-12};
    coverage_tally tally;
    std::size_t covered_at[std::size(tolerances)] = {}, cases_at[std::size(tolerances)] = {};
    std::vector<double> overestimate_at[std::size(tolerances)];
    for (const char* name : family_names) {
        const auto& cases = family(name);
        const int count = std::min<int>(property_scenes(name), static_cast<int>(cases.size()));
        for (int n = 0; n < count; ++n) {
            const auto& c = cases[static_cast<std::size_t>(n)];
            for (double f : c.mean_forces) {
                const auto& ref = c.reference(f);
                double previous = std::numeric_limits<double>::infinity();
                double previous_tolerance = 0;
                for (std::size_t t = 0; t < std::size(tolerances); ++t) {
                    const double tol = tolerances[t];
                    char tolerance_text[32];
                    std::snprintf(tolerance_text, sizeof tolerance_text, "%g", tol);
                    const std::string where = at(c, f) + ", tolerance " + tolerance_text;
                    const auto r = c.evaluate(f, tol);
                    const double truth = true_relative_error(r, ref);
                    ++tally.cases;
                    ++cases_at[t];
                    if (truth <= r.rel_error) {
                        ++tally.covered;
                        ++covered_at[t];
                    }
                    if (truth <= std::max(tol, rounding_floor(r.log_value))) ++tally.met_tolerance;
                    if (truth <= 1000 * r.rel_error) ++tally.within_factor_1000;
                    if (truth > 0) {
                        tally.overestimate.push_back(r.rel_error / truth);
                        overestimate_at[t].push_back(r.rel_error / truth);
                    }
                    if (truth / r.rel_error > tally.worst_ratio) {
                        tally.worst_ratio = truth / r.rel_error;
                        char numbers[96];
                        std::snprintf(numbers, sizeof numbers, ": true %.3g, estimate %.3g", truth, r.rel_error);
                        tally.worst = where + numbers;
                    }
                    // Below the requested tolerance the error is quadrature rounding, which
                    // moves either way with the nodes: it may grow, but not past the request.
                    EXPECT_LE(truth, std::max({previous, tol, rounding_floor(r.log_value)}))
                        << where << ": the error grew from " << previous << " at tolerance " << previous_tolerance;
                    previous = truth;
                    previous_tolerance = tol;
                }
            }
        }
    }
    const double rate = double(tally.covered) / double(tally.cases);
    std::printf("[stress] error estimate >= true error in %zu of %zu evaluations (%.2f %%); worst true/estimate %.3g at %s\n",
                tally.covered, tally.cases, 100 * rate, tally.worst_ratio, tally.worst.c_str());
    std::printf("[stress] median estimate / true error %.3g\n", median(tally.overestimate));
    for (std::size_t t = 0; t < std::size(tolerances); ++t)
        std::printf("[stress]   tolerance %g: estimate >= true error in %zu of %zu (%.2f %%), median estimate / true "
                    "error %.3g\n",
                    tolerances[t], covered_at[t], cases_at[t], 100.0 * double(covered_at[t]) / double(cases_at[t]),
                    median(overestimate_at[t]));
    std::printf("[stress] 1000 x estimate >= true error in %zu of %zu evaluations\n", tally.within_factor_1000, tally.cases);
    std::printf("[stress] true error within the requested tolerance (or 64 eps (1 + |ln P|)) in %zu of %zu evaluations\n",
                tally.met_tolerance, tally.cases);
    // Issue 7: the estimate bounds the true error in at least 99 % of evaluations.
    EXPECT_GE(rate, 0.99);
}

// P(F̄) is non-decreasing in F̄: a stronger mean force crushes at least as much.
// 46 mean forces from 1e-3 to 1e6 N per scene; a decrease is allowed only within
// the two evaluations' own error estimates.
TEST(Monotone, ProbabilityIsNonDecreasingInTheMeanForce) {
    std::size_t pairs = 0;
    for (const char* name : family_names) {
        const auto& cases = family(name);
        const int count = std::min<int>(property_scenes(name), static_cast<int>(cases.size()));
        for (int n = 0; n < count; ++n) {
            const auto& c = cases[static_cast<std::size_t>(n)];
            probability_result<double> previous{};
            double previous_f = 0;
            for (int k = 0; k <= 45; ++k) {
                const double f = std::pow(10.0, -3 + 9.0 * k / 45);

                const auto r = c.evaluate(f, 1e-12);
                if (k > 0) {
                    ++pairs;
                    // A fall counts beyond the two results' own error estimates, which
                    // cover rounding too (the tolerance test checks that they bound the
                    // true error).
                    const double slack = previous.rel_error + r.rel_error;
                    EXPECT_GE(r.log_value, previous.log_value - slack)
                        << at(c, f) << ": ln P fell from " << previous.log_value << " at F = " << previous_f;
                }
                previous = r;
                previous_f = f;
            }
        }
    }
    std::printf("[stress] monotonicity checked on %zu consecutive pairs of mean forces\n", pairs);
}
