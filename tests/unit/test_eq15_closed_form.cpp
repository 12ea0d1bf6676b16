// Eq. 15 with a characteristic stress and uniform radii: over Eq. 11's
// exponential regime ln S(x(I) | I) is a quadratic in the radius index and its
// integral an erfc difference (docs/theory.md, section 4.1); over the Gaussian
// regime S is an erfc of that quadratic, integrated by Gauss–Legendre of an order
// chosen from an a priori bound (section 4.2). Judged against
// the adaptive quadrature of the same scene at 50 digits (the generic
// composition at a tolerance below fast_path_tolerance_floor, which leaves the
// closed form out), on the paper's scene, on random scenes whose vertex of
// the quadratic falls before, inside and after the size range, and on random
// scenes whose regime break falls before, inside and after it.

#include <crushprob/force/two_regime.hpp>
#include <crushprob/paper.hpp>
#include <crushprob/probability.hpp>
#include <crushprob/size/uniform_radius.hpp>
#include <crushprob/strength/characteristic_stress.hpp>

#include <crushprob_test_support.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <vector>

using crushprob_test::options;
using crushprob_test::reference_real;
using crushprob_test::true_error;

namespace {

struct eq15_parameters {
    double a1, mu, sigma, a2, b2, theta, u_break, stress, r_min, r_max;
};

template <class Real>
auto scene_of(const eq15_parameters& p) {
    return crushprob::make_scene(crushprob::two_regime_force<Real>(Real(p.a1), Real(p.mu), Real(p.sigma), Real(p.a2),
                                                                   Real(p.b2), Real(p.theta), Real(p.u_break)),
                                 crushprob::characteristic_stress_strength<Real>(Real(p.stress)),
                                 crushprob::uniform_radius<Real>(Real(p.r_min), Real(p.r_max)));
}

reference_real quadrature_log_probability(const eq15_parameters& p, double fbar) {
    return crushprob::crush_probability(scene_of<reference_real>(p), reference_real(fbar),
                                        options(reference_real("1e-30")))
        .log_value;
}

// The paper's constants (docs/theory.md § 4; radii of the DEM runs, 1–2 mm).
const eq15_parameters paper{0.74, 0.40, 0.34, 20.3, -4.67, -41.6, 0.9, 40e6, 1e-3, 2e-3};

constexpr double eps = std::numeric_limits<double>::epsilon();

}  // namespace

TEST(Eq15ClosedForm, ThePaperSceneAgreesWithFiftyDigitQuadratureAtEveryTolerance) {
    // Below F̄ ≈ 135 N every grain is in the exponential regime: the whole size
    // integral is one closed-form piece (1 evaluation; the quadrature spent 34–64),
    // at the integrand's own scale, whose exponential's argument reaches −58 at
    // 10 N: rounded to double it alone would cost P ε|argument|, 1.7e-15 there.
    const auto scene = scene_of<double>(paper);
    for (double fbar = 10; fbar <= 300; fbar += 10) {
        const reference_real reference = quadrature_log_probability(paper, fbar);
        for (double tolerance : {1e-4, 1e-6, 1e-9, 1e-12}) {
            const auto r = crushprob::crush_probability(scene, fbar, options(tolerance));
            const double error = true_error(r, reference);
            EXPECT_LE(error, r.rel_error) << "F = " << fbar << " tol " << tolerance;
            EXPECT_LE(error, tolerance) << "F = " << fbar << " tol " << tolerance;
            if (fbar <= 130) {
                // No quadrature left: rounding only, at any tolerance.
                EXPECT_EQ(r.evaluations, 1u) << "F = " << fbar;
                if (tolerance < crushprob::detail::two_regime_in_real_tolerance<double>()) {
                    // The exponent in long double: ln P is itself rounded to ε|ln P|
                    // (up to 1e-15 here); P is not.
                    EXPECT_LE(error, 2e-15) << "F = " << fbar << " tol " << tolerance;
                    EXPECT_LE(crushprob_test::relative_difference(r.value, exp(reference)), 1e-15)
                        << "F = " << fbar << " tol " << tolerance;
                } else {
                    // The exponent in double: its rounding, a few ε of terms about |ln P|.
                    EXPECT_LE(error, 16 * eps * (1 + std::fabs(double(reference)))) << "F = " << fbar << " tol " << tolerance;
                }
            } else {
                // The Gaussian-regime piece by Gauss–Legendre of the order its a priori
                // bound picks, beside the closed form: 4–10 evaluations at 1e-4, 7–22
                // at 1e-12 (on the adaptive 21-point panels it took 12 and 26, and 34
                // and 48 above 250 N).
                EXPECT_LE(r.evaluations, 22u) << "F = " << fbar << " tol " << tolerance;
                if (tolerance < 1e-9) {
                    EXPECT_LE(crushprob_test::relative_difference(r.value, exp(reference)), 1e-15)
                        << "F = " << fbar << " tol " << tolerance;
                }
            }
        }
    }
}

TEST(Eq15ClosedForm, ExponentsOfHundredsFormedInDoubleStayAtTheirRounding) {
    // At and above two_regime_in_real_tolerance the pieces form their exponents
    // in double. Where the closed form is taken unscaled its argument is a few
    // hundred; from 0.9 to 3 N the paper's ln P runs from −630 to −190 (below,
    // P leaves the normal numbers and the scaled quadrature takes over), and the
    // rounding of the argument, ε|argument|, is the whole error.
    const auto scene = scene_of<double>(paper);
    for (double fbar : {0.9, 1.0, 1.5, 2.0, 3.0}) {
        const reference_real reference = quadrature_log_probability(paper, fbar);
        const double bound = 16 * eps * (1 + std::fabs(double(reference)));
        for (double tolerance : {1e-4, 1e-6, 1e-9, 1e-10, 1e-12}) {
            const auto r = crushprob::crush_probability(scene, fbar, options(tolerance));
            const double error = true_error(r, reference);
            EXPECT_EQ(r.evaluations, 1u) << "F = " << fbar << " tol " << tolerance;
            EXPECT_LE(error, r.rel_error) << "F = " << fbar << " tol " << tolerance;
            EXPECT_LE(error, bound) << "F = " << fbar << " tol " << tolerance;
        }
    }
}

TEST(Eq15ClosedForm, PiecesAgreeWithFiftyDigitQuadratureOnEitherSideOfTheVertexAndAcrossIt) {
    // u_break far below every u makes the whole range exponential; the vertex
    // J₀ = −tan θ/(2k) of the quadratic in J = ρ + I then moves with F̄ through
    // [ρ, ρ + 1] (θ < 0), stays below it (θ > 0) or lies far above it (large F̄).
    std::mt19937_64 rng(20261217);
    std::uniform_real_distribution<double> unit(0, 1);
    int answered = 0, evaluations = 0;
    for (int trial = 0; trial < 40; ++trial) {
        eq15_parameters p = paper;
        p.u_break = -5;
        p.theta = -80 + 160 * unit(rng);
        p.b2 = -std::pow(10.0, -1 + 2 * unit(rng));
        p.a2 = std::pow(10.0, -2 + 4 * unit(rng));
        p.stress = 40e6 * std::pow(10.0, -1 + 2 * unit(rng));
        p.r_min = 1e-3 * std::pow(10.0, -1 + 2 * unit(rng));
        p.r_max = p.r_min * (1.01 + 9 * unit(rng));
        const auto scene = scene_of<double>(p);
        const double k = 4 * p.stress * (p.r_max - p.r_min) * (p.r_max - p.r_min);
        const double tan_theta = std::tan(p.theta * 3.14159265358979 / 180);
        // Where the vertex crosses the middle of the range (for θ < 0), and decades around.
        const double rho = p.r_min / (p.r_max - p.r_min);
        const double at_vertex = tan_theta < 0 ? -tan_theta / (2 * (rho + 0.5)) : 1;
        for (double scale : {1e-3, 0.3, 1.0, 3.0, 1e3}) {
            const double fbar = k / at_vertex * scale;
            const reference_real reference = quadrature_log_probability(p, fbar);
            for (double tolerance : {1e-6, 1e-12}) {
                const auto r = crushprob::crush_probability(scene, fbar, options(tolerance));
                const double error = true_error(r, reference);
                EXPECT_LE(error, r.rel_error) << "trial " << trial << " F = " << fbar << " tol " << tolerance;
                // Pieces over which S falls by under an e-fold go to the bounded
                // Gauss–Legendre rule, which meets the tolerance, not rounding
                // (at 1e-12, 1e-13 all the same).
                EXPECT_LE(error, tolerance < 1e-9 ? 1e-13 : tolerance) << "trial " << trial << " F = " << fbar << " tol " << tolerance;
                // One piece (u_break is below every u: no cut), so a closed form is 1 evaluation.
                answered += r.evaluations == 1;
                evaluations += 1;
            }
        }
    }
    std::printf("closed form answered %d of %d evaluations\n", answered, evaluations);
    EXPECT_GE(answered, evaluations / 2);
}

TEST(Eq15ClosedForm, GaussianRegimePiecesMeetTheirToleranceOnRandomScenes) {
    // F̄ puts x = Φ/F̄ of the middle radius at a multiple of u_break: the whole range
    // in the Gaussian regime (large F̄), the break inside it, or beyond it.
    std::mt19937_64 rng(20261219);
    std::uniform_real_distribution<double> unit(0, 1);
    std::size_t most_evaluations = 0;
    for (int trial = 0; trial < 16; ++trial) {
        eq15_parameters p = paper;
        p.a1 = 0.2 + 1.5 * unit(rng);
        p.mu = 2 * unit(rng) - 0.5;
        p.sigma = 0.05 + 0.6 * unit(rng);
        p.u_break = p.mu + p.sigma * (4 * unit(rng) - 1);
        p.theta = -60 + 90 * unit(rng);
        p.stress = 40e6 * std::pow(10.0, -1 + 2 * unit(rng));
        p.r_max = p.r_min * (1.2 + 4 * unit(rng));
        const auto scene = scene_of<double>(p);
        const double r_middle = (p.r_min + p.r_max) / 2;
        const double u_scale = std::abs(p.u_break) + 0.1;
        for (double scale : {0.1, 0.5, 1.0, 2.0}) {
            const double fbar = 4 * p.stress * r_middle * r_middle / (u_scale * scale);
            const reference_real reference = quadrature_log_probability(p, fbar);
            for (double tolerance : {1e-4, 1e-8, 1e-12}) {
                const auto r = crushprob::crush_probability(scene, fbar, options(tolerance));
                const double error = true_error(r, reference);
                EXPECT_LE(error, r.rel_error) << "trial " << trial << " F = " << fbar << " tol " << tolerance;
                EXPECT_LE(error, tolerance) << "trial " << trial << " F = " << fbar << " tol " << tolerance;
                most_evaluations = std::max(most_evaluations, std::size_t(r.evaluations));
            }
        }
    }
    std::printf("at most %zu evaluations per point\n", most_evaluations);
}

TEST(Eq15ClosedForm, AVertexInsideTheRangeIsOnePieceOfErfs) {
    // θ = −60°, radii 1–2 mm (ρ = 1): the vertex J₀ = −tan θ/(2k) sits at the
    // middle of the range, J₀ = 1.5, where k = tan 60°/3; B2 = −50 makes ln S fall
    // by 3.6 e-folds to either end, the same at both.
    eq15_parameters p = paper;
    p.u_break = -5;
    p.theta = -60;
    p.b2 = -50;
    const double k = std::tan(60 * 3.14159265358979323846 / 180) / 3;
    const double fbar = 4 * p.stress * (p.r_max - p.r_min) * (p.r_max - p.r_min) / k;
    const reference_real reference = quadrature_log_probability(p, fbar);
    for (double tolerance : {1e-4, 1e-12}) {
        const auto r = crushprob::crush_probability(scene_of<double>(p), fbar, options(tolerance));
        EXPECT_EQ(r.evaluations, 1u);
        // The exponent's terms are about 43 (B2 sin θ ρ): their rounding in the
        // double model's constants (sin θ, cos θ) is 43ε, 1e-14.
        EXPECT_LE(true_error(r, reference), 1e-14) << tolerance;
        EXPECT_LE(true_error(r, reference), r.rel_error) << tolerance;
    }
}

TEST(Eq15ClosedForm, TheNormalisedModelKeepsTheQuadrature) {
    // Dividing by S(0 | I) at each I breaks the Gaussian form: no piece is closed.
    const auto scene = crushprob::make_scene(scene_of<double>(paper).force.normalised(),
                                             scene_of<double>(paper).strength, scene_of<double>(paper).size);
    for (double fbar : {20.0, 100.0}) {
        const auto r = crushprob::crush_probability(scene, fbar, options(1e-9));
        EXPECT_GT(r.evaluations, 3u) << fbar;
    }
}
