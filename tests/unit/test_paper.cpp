// The paper's model factories (crushprob/paper.hpp): their constants are the
// printed decimals at every precision, and the models they build reproduce the
// independent 40-digit spot values of shared/paper/NOTES.md when Eqs. 7, 8 and
// 15 are evaluated here from the paper's formulas (closed forms written out in
// this file, at 50 digits, reading only the factories' parameters), and when
// the library evaluates the factories' scenes in double.

#include <crushprob/paper.hpp>

#include <crushprob_test_support.hpp>

#include <boost/math/constants/constants.hpp>
#include <boost/math/quadrature/tanh_sinh.hpp>
#include <boost/math/special_functions/erf.hpp>
#include <boost/math/tools/roots.hpp>

#include <cmath>
#include <cstdint>
#include <vector>

using crushprob_test::reference_real;

namespace {

using R = reference_real;

// shared/paper/NOTES.md, "Spot values": printed constants, no renormalisation.
struct spot_row {
    double fbar, eq7, eq8, eq15;
};
const spot_row spot_values[] = {
    {20, 3.63910066548933e-25, 8.51797679671026e-14, 7.95149059787639e-14},
    {40, 1.99805781728314e-9, 5.9440861665464e-7, 1.92693147653068e-7},
    {80, 5.96643247211233e-4, 2.17744462145783e-3, 4.50486657622566e-4},
    {150, 2.78073721836054e-2, 1.32192123180153e-1, 2.53075294702554e-2},
};

double relative(const R& value, double reference) { return std::abs(static_cast<double>(value / R(reference) - 1)); }

/// Eq. 1's survival for an integer power b: S(x) = e^{ca−d} c^{−(b+1)} Γ(b+1, z), z = c(x+a),
/// with Γ(n+1, z) = n! e^{−z} Σ_{k≤n} z^k/k! — a finite sum, exact at any precision.
R eq1_survival(const crushprob::power_exponential_force<R>& g, const R& x) {
    const R z = g.c() * (x + g.a());
    const int n = static_cast<int>(g.b());
    R term = 1, sum = 1, factorial = 1;
    for (int k = 1; k <= n; ++k) {
        term *= z / k;
        sum += term;
        factorial *= k;
    }
    return exp(g.c() * g.a() - g.d() - z) * factorial * sum / pow(g.c(), g.b() + 1);
}

/// Eq. 6 with h(Φ) = k Φ^{−1/2} on [Φmin, Φmax], after Φ = t²: P = 2k ∫ S(t²/F̄) dt.
template <class Survival>
R over_eq3(const crushprob::power_law_strength<R>& h, const Survival& survival, const R& fbar) {
    boost::math::quadrature::tanh_sinh<R> quadrature;
    return 2 * h.k() *
           quadrature.integrate([&](const R& t) { return survival(t * t / fbar); }, sqrt(h.lower()), sqrt(h.upper()), R("1e-32"));
}

/// Eq. 8 in closed form: 2k (α/β) ∫ e^{−β t²/F̄} dt = 2k (α/β) (√π/2) √(F̄/β) [erfc(q√Φmin) − erfc(q√Φmax)],
/// q = √(β/F̄); the formula as printed, also where Φ/F̄ < 2 leaves Eq. 2's domain.
R eq8_closed_form(const crushprob::exponential_tail_force<R>& g, const crushprob::power_law_strength<R>& h, const R& fbar) {
    const R q = sqrt(g.beta() / fbar);
    return 2 * h.k() * (g.alpha() / g.beta()) * sqrt(boost::math::constants::pi<R>()) / 2 / q *
           (boost::math::erfc(q * sqrt(h.lower())) - boost::math::erfc(q * sqrt(h.upper())));
}

/// Eq. 11's conditional survival written out: with u = f cos θ + I sin θ (du = cos θ df),
/// the Gaussian piece integrates to A1/cos θ [Φ_N(z_break) − Φ_N(z(x))] below the break
/// f* = (u_break − I sin θ)/cos θ, the exponential piece to A2 e^{B2 u}/(−B2 cos θ) above it.
R eq11_survival(const crushprob::two_regime_force<R>& g, const R& x, const R& index) {
    const R angle = g.theta_deg() * boost::math::constants::pi<R>() / 180;
    const R cos_t = cos(angle), sin_t = sin(angle);
    const R f_break = (g.u_break() - index * sin_t) / cos_t;
    const R upper_start = x > f_break ? x : f_break;
    R s = g.A2() * exp(g.B2() * (upper_start * cos_t + index * sin_t)) / (-g.B2() * cos_t);
    if (x < f_break) {
        const R root2 = boost::math::constants::root_two<R>();
        const R z_x = (x * cos_t + index * sin_t - g.mu()) / g.sigma();
        const R z_break = (g.u_break() - g.mu()) / g.sigma();
        // Φ_N(b) − Φ_N(a) = [erfc(−b/√2) − erfc(−a/√2)]/2
        s += g.A1() / cos_t * (boost::math::erfc(-z_break / root2) - boost::math::erfc(-z_x / root2)) / 2;
    }
    return s;
}

/// Eq. 15: P = ∫_0^1 S(4σR(I)²/F̄ | I) dI (k = 1), split where x(I) crosses the break f*(I),
/// the kink of the integrand.
R eq15_direct(const crushprob::two_regime_force<R>& g, const crushprob::characteristic_stress_strength<R>& strength,
              const crushprob::uniform_radius<R>& radii, const R& fbar) {
    const R angle = g.theta_deg() * boost::math::constants::pi<R>() / 180;
    auto x_of = [&](const R& i) {
        const R r = radii.radius_min() + i * (radii.radius_max() - radii.radius_min());
        return 4 * strength.sigma() * r * r / fbar;
    };
    auto gap = [&](const R& i) { return x_of(i) - (g.u_break() - i * sin(angle)) / cos(angle); };
    std::vector<R> cuts{R(0)};
    const int scan = 64;
    for (int k = 0; k < scan; ++k) {
        const R lo = R(k) / scan, hi = R(k + 1) / scan;
        if ((gap(lo) < 0) != (gap(hi) < 0)) {
            std::uintmax_t iterations = 200;
            const auto root = boost::math::tools::toms748_solve(gap, lo, hi, boost::math::tools::eps_tolerance<R>(160), iterations);
            cuts.push_back((root.first + root.second) / 2);
        }
    }
    cuts.push_back(R(1));
    boost::math::quadrature::tanh_sinh<R> quadrature;
    R total = 0;
    for (std::size_t k = 0; k + 1 < cuts.size(); ++k)
        total += quadrature.integrate([&](const R& i) { return eq11_survival(g, x_of(i), i); }, cuts[k], cuts[k + 1], R("1e-32"));
    return total;
}

}  // namespace

TEST(PaperFactories, DoubleConstantsAreThePrintedLiterals) {
    const auto g1 = crushprob::paper::eq1_force();
    EXPECT_EQ(g1.a(), 2.6);
    EXPECT_EQ(g1.b(), 53.0);
    EXPECT_EQ(g1.c(), 15.0);
    EXPECT_EQ(g1.d(), 54.0);
    const auto g2 = crushprob::paper::eq2_force();
    EXPECT_EQ(g2.alpha(), 247.0);
    EXPECT_EQ(g2.beta(), 3.77);
    EXPECT_EQ(g2.domain_lower(), 2.0);
    const auto h = crushprob::paper::eq3_strength();
    EXPECT_EQ(h.k(), 0.0395);
    EXPECT_EQ(h.exponent(), -0.5);
    EXPECT_EQ(h.lower(), 160.0);
    EXPECT_EQ(h.upper(), 640.0);
    const auto g11 = crushprob::paper::eq11_force();
    EXPECT_EQ(g11.A1(), 0.74);
    EXPECT_EQ(g11.mu(), 0.40);
    EXPECT_EQ(g11.sigma(), 0.34);
    EXPECT_EQ(g11.A2(), 20.3);
    EXPECT_EQ(g11.B2(), -4.67);
    EXPECT_EQ(g11.theta_deg(), -41.6);
    EXPECT_EQ(g11.u_break(), 0.9);
    EXPECT_EQ(crushprob::paper::eq14_strength().sigma(), 40e6);
    EXPECT_EQ(crushprob::paper::dem_radii().radius_min(), 1e-3);
    EXPECT_EQ(crushprob::paper::dem_radii().radius_max(), 2e-3);
    EXPECT_EQ(crushprob::paper::eq3_strength<long double>().k(), 0.0395L);
    EXPECT_EQ(crushprob::paper::eq11_force<long double>().B2(), -4.67L);
}

TEST(PaperFactories, FiftyDigitConstantsAreThePrintedDecimalsNotTheNearestDoubles) {
    const auto g1 = crushprob::paper::eq1_force<R>();
    EXPECT_EQ(g1.a(), R("2.6"));
    EXPECT_NE(g1.a(), R(2.6));  // the double nearest 2.6 differs from 2.6 in the 17th digit
    EXPECT_EQ(crushprob::paper::eq2_force<R>().beta(), R("3.77"));
    EXPECT_EQ(crushprob::paper::eq3_strength<R>().k(), R("0.0395"));
    const auto g11 = crushprob::paper::eq11_force<R>();
    EXPECT_EQ(g11.A1(), R("0.74"));
    EXPECT_EQ(g11.mu(), R("0.4"));
    EXPECT_EQ(g11.sigma(), R("0.34"));
    EXPECT_EQ(g11.A2(), R("20.3"));
    EXPECT_EQ(g11.B2(), R("-4.67"));
    EXPECT_EQ(g11.theta_deg(), R("-41.6"));
    EXPECT_EQ(g11.u_break(), R("0.9"));
    EXPECT_EQ(crushprob::paper::dem_radii<R>().radius_min(), R("0.001"));
}

TEST(PaperFactories, AsDoubleConstantsAreTheDoublesInAnyPrecision) {
    using crushprob::paper::as_double;
    const auto g1 = crushprob::paper::eq1_force<R, as_double>();
    EXPECT_EQ(g1.a(), R(2.6));
    EXPECT_NE(g1.a(), R("2.6"));
    EXPECT_EQ((crushprob::paper::eq2_force<R, as_double>().beta()), R(3.77));
    EXPECT_EQ((crushprob::paper::eq3_strength<R, as_double>().k()), R(0.0395));
    EXPECT_EQ((crushprob::paper::eq11_force<R, as_double>().theta_deg()), R(-41.6));
    EXPECT_EQ((crushprob::paper::dem_radii<R, as_double>().radius_min()), R(1e-3));
    EXPECT_EQ((crushprob::paper::eq2_force<long double, as_double>().beta()), static_cast<long double>(3.77));
    EXPECT_NE((crushprob::paper::eq2_force<long double, as_double>().beta()), 3.77L);
    // The scenes pass the choice on to their models.
    EXPECT_EQ((crushprob::paper::eq15_scene<R, as_double>().force.A2()), R(20.3));
    EXPECT_EQ((crushprob::paper::eq7_scene<R, as_double>().force.a()), R(2.6));
    EXPECT_EQ((crushprob::paper::eq8_scene<R, as_double>().strength.k()), R(0.0395));
}

TEST(PaperFactories, PrintedMassesMatchTheNotes) {
    // NOTES.md: Eq. 1 has mass 0.399790 over f ≥ 0, Eq. 2 puts 0.0348 above f = 2, Eq. 3 integrates to 0.99928.
    EXPECT_LT(relative(eq1_survival(crushprob::paper::eq1_force<R>(), R(0)), 0.399790), 1e-6);
    const auto g2 = crushprob::paper::eq2_force<R>();
    EXPECT_LT(relative(g2.alpha() / g2.beta() * exp(-2 * g2.beta()), 0.0348), 2e-3);
    const auto h = crushprob::paper::eq3_strength<R>();
    EXPECT_LT(relative(2 * h.k() * (sqrt(h.upper()) - sqrt(h.lower())), 0.99928), 5e-6);
}

TEST(PaperFactories, FactoriesReproduceTheSpotValuesFromThePapersFormulas) {
    const auto g1 = crushprob::paper::eq1_force<R>();
    const auto g2 = crushprob::paper::eq2_force<R>();
    const auto h = crushprob::paper::eq3_strength<R>();
    const auto g11 = crushprob::paper::eq11_force<R>();
    const auto strength = crushprob::paper::eq14_strength<R>();
    const auto radii = crushprob::paper::dem_radii<R>();
    for (const auto& row : spot_values) {
        const R fbar(row.fbar);
        // NOTES.md prints 15 significant digits.
        EXPECT_LT(relative(over_eq3(h, [&](const R& x) { return eq1_survival(g1, x); }, fbar), row.eq7), 1e-14) << row.fbar;
        EXPECT_LT(relative(eq8_closed_form(g2, h, fbar), row.eq8), 1e-14) << row.fbar;
        EXPECT_LT(relative(eq15_direct(g11, strength, radii, fbar), row.eq15), 1e-14) << row.fbar;
    }
}

TEST(PaperFactories, LibraryScenesOfTheFactoriesReproduceTheSpotValues) {
    for (const auto& row : spot_values) {
        const auto p7 = crushprob::crush_probability(crushprob::paper::eq7_scene(), row.fbar);
        const auto p8 = crushprob::crush_probability(crushprob::paper::eq8_scene(), row.fbar);
        const auto p15 = crushprob::crush_probability(crushprob::paper::eq15_scene(), row.fbar);
        EXPECT_NEAR(p7.value / row.eq7, 1.0, 1e-12) << row.fbar;
        EXPECT_NEAR(p8.value / row.eq8, 1.0, 1e-12) << row.fbar;
        EXPECT_NEAR(p15.value / row.eq15, 1.0, 1e-12) << row.fbar;
        // Eq. 2 holds only for f > 2: with Φ ≥ 160 N that is F̄ ≤ 80 N (NOTES.md).
        EXPECT_EQ(p8.valid, row.fbar <= 80) << row.fbar;
    }
}
