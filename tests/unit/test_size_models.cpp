// Size models: double against cpp_bin_float_50, cdf against the integral of
// the pdf, quantile round trips, grading tables by number and by mass, bad input.

#include <crushprob/size/sieve_table.hpp>
#include <crushprob/size/truncated_lognormal.hpp>
#include <crushprob/size/uniform_radius.hpp>

#include <boost/math/quadrature/gauss_kronrod.hpp>
#include <boost/multiprecision/cpp_bin_float.hpp>

#include <crushprob_test_support.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace {

using mp = crushprob_test::reference_real;
using mp_function = std::function<mp(const mp&)>;
using crushprob::size_basis;

const double nan = std::numeric_limits<double>::quiet_NaN();
const double inf = std::numeric_limits<double>::infinity();

/// |x - ref| / |ref|; below the smallest normal double, within that smallest normal.
double relative_error(double x, const mp& ref) {
    const mp tiny(std::numeric_limits<double>::min());
    if (abs(ref) < tiny) return abs(mp(x) - ref) <= tiny ? 0.0 : inf;
    return static_cast<double>(abs((mp(x) - ref) / ref));
}

/// ∫_a^b f at 50 digits; one instantiation of the integrator for the file.
mp integrate(const mp_function& f, const mp& a, const mp& b) {
    return boost::math::quadrature::gauss_kronrod<mp, 31>::integrate(f, a, b, 12, mp(1e-35));
}

/// The expression throws invalid_parameter naming the parameter (a string literal).
#define EXPECT_INVALID(expression, parameter)                                        \
    EXPECT_TRUE(crushprob_test::throws_naming<crushprob::invalid_parameter>(        \
        [&] { (void)(expression); }, {"'" parameter "'"}))

/// A grid of radius indices dense at both ends, where the tails live.
std::vector<double> index_grid(const std::vector<double>& extra = {}) {
    std::vector<double> grid{0,   1e-300, 1e-15, 1e-12, 1e-9, 1e-6,     1e-3,      0.01,
                             0.1, 0.25,   0.5,   0.75,  0.9,  1 - 1e-6, 1 - 1e-12, 1};
    grid.insert(grid.end(), extra.begin(), extra.end());
    return grid;
}
const std::vector<double> probabilities{0,   1e-300, 1e-15, 1e-9, 1e-4, 0.01,     0.2,       0.5,
                                        0.8, 0.99,   0.999, 1 - 1e-9, 1 - 1e-15, 1};

template <class Double, class Multi>
void expect_agreement(const Double& d, const Multi& m, const std::vector<double>& indices,
                      const std::vector<double>& ps, double tolerance = 1e-13) {
    for (double i : indices) {
        EXPECT_LE(relative_error(d.pdf(i), m.pdf(mp(i))), tolerance) << "pdf at " << i;
        EXPECT_LE(relative_error(d.cdf(i), m.cdf(mp(i))), tolerance) << "cdf at " << i;
    }
    for (double p : ps)
        EXPECT_LE(relative_error(d.quantile(p), m.quantile(mp(p))), tolerance) << "quantile at " << p;
    EXPECT_LE(relative_error(d.radius_min(), m.radius_min()), 1e-16);
    EXPECT_LE(relative_error(d.radius_max(), m.radius_max()), 1e-16);
}

/// cdf(b) - cdf(a) = ∫_a^b pdf, at 50 digits, on consecutive grid points.
template <class Multi>
void expect_cdf_is_integral(const Multi& m, const std::vector<mp>& points) {
    for (std::size_t j = 0; j + 1 < points.size(); ++j) {
        const mp& a = points[j];
        const mp& b = points[j + 1];
        const mp area = integrate([&m](const mp& x) { return m.pdf(x); }, a, b);
        EXPECT_LT(static_cast<double>(abs((m.cdf(b) - m.cdf(a) - area) / area)), 1e-28)
            << "on [" << points[j] << ", " << points[j + 1] << "]";
    }
}

/// quantile(cdf(I)) = I and cdf(quantile(p)) = p, to the conditioning of each.
template <class Model>
void expect_round_trip(const Model& model, const std::vector<double>& indices,
                       const std::vector<double>& ps, double tolerance = 1e-13) {
    const double eps = std::numeric_limits<double>::epsilon();
    for (double i : indices) {
        const double p = model.cdf(i);
        EXPECT_NEAR(model.quantile(p), i, tolerance * i + 4 * eps * p / model.pdf(i))
            << "quantile(cdf) at " << i;
    }
    for (double p : ps) {
        const double i = model.quantile(p);
        EXPECT_NEAR(model.cdf(i), p, tolerance * p + 4 * eps * i * model.pdf(i))
            << "cdf(quantile) at " << p;
    }
}

/// The checks every size model shares for bad arguments of its functions.
template <class Model>
void expect_bad_arguments_rejected(const Model& s) {
    EXPECT_INVALID(s.pdf(nan), "I");
    EXPECT_INVALID(s.cdf(nan), "I");
    for (double bad : {nan, -1e-300, 1.5, inf}) {
        EXPECT_INVALID(s.quantile(bad), "p");
        EXPECT_INVALID(s.radius(bad), "I");
    }
    for (double bad : {nan, 0.0, s.radius_min() * (1 - 1e-9), s.radius_max() * (1 + 1e-9), inf})
        EXPECT_INVALID(s.index(bad), "R");
}

// ----------------------------------------------------------- uniform radius

TEST(UniformRadius, IsUniformInTheIndex) {
    const crushprob::uniform_radius<double> s(1e-3, 2e-3);
    EXPECT_EQ(s.radius_min(), 1e-3);
    EXPECT_EQ(s.radius_max(), 2e-3);
    EXPECT_EQ(s.radius(0), 1e-3);
    EXPECT_EQ(s.radius(1), 2e-3);
    EXPECT_NEAR(s.radius(0.25), 1.25e-3, 1e-18);
    EXPECT_NEAR(s.index(1.75e-3), 0.75, 1e-15);
    EXPECT_EQ(s.index(2e-3), 1);
    EXPECT_EQ(s.pdf(0.3), 1);
    EXPECT_EQ(s.pdf(-0.1), 0);
    EXPECT_EQ(s.pdf(1.1), 0);
    EXPECT_EQ(s.cdf(0.3), 0.3);
    EXPECT_EQ(s.cdf(-1), 0);
    EXPECT_EQ(s.cdf(2), 1);
    EXPECT_EQ(s.quantile(0.7), 0.7);
    EXPECT_TRUE(s.break_points().empty());
    // R(I) rounds to ε·R, so I(R(I)) is good to ε·R/(Rmax - Rmin) absolutely.
    for (double i : {0.0, 1e-12, 0.4, 0.6, 1 - 1e-12, 1.0})
        EXPECT_NEAR(s.index(s.radius(i)), i, 2 * std::numeric_limits<double>::epsilon() * 2);
    const crushprob::uniform_radius<mp> m{mp(1e-3), mp(2e-3)};
    expect_agreement(s, m, index_grid(), probabilities);
    for (double i : index_grid()) EXPECT_LE(relative_error(s.radius(i), m.radius(mp(i))), 1e-15);
}

TEST(UniformRadius, RejectsBadInput) {
    using S = crushprob::uniform_radius<double>;
    for (double bad : {nan, inf, -inf, 0.0, -1e-3}) EXPECT_INVALID(S(bad, 2e-3), "r_min");
    for (double bad : {nan, inf, 1e-3, 0.5e-3}) EXPECT_INVALID(S(1e-3, bad), "r_max");
    expect_bad_arguments_rejected(S(1e-3, 2e-3));
}

// -------------------------------------------------------------- sieve table

const std::vector<double> table_d{1e-3, 1.5e-3, 2e-3, 3e-3, 4e-3};
const std::vector<double> table_p{0, 10, 40, 85, 100};

template <class R>
crushprob::sieve_table_size<R> table(size_basis basis) {
    return crushprob::sieve_table_size<R>(std::vector<R>(table_d.begin(), table_d.end()),
                                          std::vector<R>(table_p.begin(), table_p.end()), basis);
}

double index_of_diameter(double d) { return (d - table_d.front()) / (table_d.back() - table_d.front()); }

std::vector<double> table_nodes() {
    std::vector<double> nodes;
    for (double d : table_d) nodes.push_back(index_of_diameter(d));
    return nodes;
}

TEST(SieveTableByNumber, IsLinearInDiameterBetweenRows) {
    const auto s = table<double>(size_basis::number);
    EXPECT_EQ(s.basis(), size_basis::number);
    EXPECT_EQ(s.radius_min(), 0.5e-3);
    EXPECT_EQ(s.radius_max(), 2e-3);
    for (std::size_t j = 0; j < table_d.size(); ++j)
        EXPECT_NEAR(s.cdf(index_of_diameter(table_d[j])), table_p[j] / 100, 1e-15) << "row " << j;
    // Half way through the 2-3 mm segment: half way from 40 % to 85 %.
    EXPECT_NEAR(s.cdf(index_of_diameter(2.5e-3)), 0.625, 1e-15);
    // The density in I is ΔP / ΔI on each segment.
    EXPECT_NEAR(s.pdf(index_of_diameter(2.5e-3)),
                0.45 / (index_of_diameter(3e-3) - index_of_diameter(2e-3)), 1e-13);
    EXPECT_NEAR(s.quantile(0.625), index_of_diameter(2.5e-3), 1e-15);
    const auto breaks = s.break_points();
    const auto nodes = table_nodes();
    ASSERT_EQ(breaks.size(), 3u);
    for (std::size_t j = 0; j < breaks.size(); ++j) EXPECT_NEAR(breaks[j], nodes[j + 1], 1e-15);
}

TEST(SieveTableByMass, NumberDensityIsMassDensityOverDiameterCubed) {
    const auto s = table<double>(size_basis::mass);
    const auto m = table<mp>(size_basis::mass);
    // Reference from the table alone: mass density c_j on each segment,
    // number density ∝ c_j / D³, integrated at 50 digits.
    std::vector<mp> mass_density;
    for (std::size_t j = 0; j + 1 < table_d.size(); ++j)
        mass_density.push_back(mp(table_p[j + 1] - table_p[j]) / 100 /
                               (mp(table_d[j + 1]) - mp(table_d[j])));
    auto number_between = [&](const mp& lo, const mp& hi) {
        mp total = 0;
        for (std::size_t j = 0; j + 1 < table_d.size(); ++j) {
            const mp a = lo > mp(table_d[j]) ? lo : mp(table_d[j]);
            const mp b = hi < mp(table_d[j + 1]) ? hi : mp(table_d[j + 1]);
            if (a < b) total += integrate([&](const mp& d) { return mass_density[j] / (d * d * d); }, a, b);
        }
        return total;
    };
    const mp all = number_between(mp(table_d.front()), mp(table_d.back()));
    for (double d : {1e-3, 1.0001e-3, 1.2e-3, 1.5e-3, 1.8e-3, 2e-3, 2.5e-3, 3.9e-3, 4e-3}) {
        const double i = index_of_diameter(d);
        const mp reference = number_between(mp(table_d.front()), mp(d)) / all;
        EXPECT_LE(relative_error(s.cdf(i), reference), 1e-13) << "cdf at D = " << d;
        // The number density, as a density in I (dD/dI = D_max - D_min).
        const std::size_t j = std::min<std::size_t>(
            std::upper_bound(table_d.begin(), table_d.end(), d) - table_d.begin() - 1, 3);
        const mp density = mass_density[j] / (mp(d) * mp(d) * mp(d)) / all *
                           (mp(table_d.back()) - mp(table_d.front()));
        EXPECT_LE(relative_error(s.pdf(i), density), 1e-13) << "pdf at D = " << d;
    }
    // Weighting the number density by D³ gives back the mass percentages.
    auto mass_below = [&](double i_hi) {
        return integrate(
            [&m](const mp& i) {
                const mp d = 2 * m.radius(i);
                return d * d * d * m.pdf(i);
            },
            mp(0), mp(i_hi));
    };
    mp total_mass = 0;
    const auto nodes = table_nodes();
    for (std::size_t j = 0; j + 1 < nodes.size(); ++j)
        total_mass += integrate(
            [&m](const mp& i) {
                const mp d = 2 * m.radius(i);
                return d * d * d * m.pdf(i);
            },
            mp(nodes[j]), mp(nodes[j + 1]));
    for (std::size_t j = 1; j + 1 < nodes.size(); ++j) {
        mp below = 0;
        for (std::size_t k = 0; k < j; ++k) below += mass_below(nodes[k + 1]) - mass_below(nodes[k]);
        EXPECT_NEAR(static_cast<double>(below / total_mass), table_p[j] / 100, 1e-14) << "row " << j;
    }
}

TEST(SieveTable, DoubleAgreesWithFiftyDigits) {
    const auto nodes = table_nodes();
    std::vector<double> extra;
    for (double x : nodes) {
        extra.push_back(x * (1 - 1e-12));
        extra.push_back(x * (1 + 1e-12));
    }
    for (size_basis basis : {size_basis::number, size_basis::mass}) {
        const auto d = table<double>(basis);
        const auto m = table<mp>(basis);
        expect_agreement(d, m, index_grid(extra), probabilities);
        expect_round_trip(d, {1e-12, 0.01, 0.2, 0.5, 0.9, 1 - 1e-9}, {1e-12, 0.05, 0.5, 0.999});
        // Panels end exactly at the 50-digit model's rows, where its pdf jumps.
        std::vector<mp> points{mp(0), mp(1e-6)};
        for (const mp& row : m.break_points()) points.push_back(row);
        points.push_back(mp(1));
        expect_cdf_is_integral(m, points);
    }
}

TEST(SieveTable, QuantileSkipsRowsWithoutGrains) {
    // No grains between the first two rows nor between the middle ones.
    const std::vector<double> d{1e-3, 2e-3, 3e-3, 4e-3, 5e-3};
    const std::vector<double> p{0, 0, 50, 50, 100};
    for (size_basis basis : {size_basis::number, size_basis::mass}) {
        const crushprob::sieve_table_size<double> s(d, p, basis);
        EXPECT_EQ(s.pdf(0.1), 0);
        EXPECT_EQ(s.pdf(0.6), 0);
        EXPECT_EQ(s.quantile(0), 0);
        // The smallest I with cdf >= p: the start of the next populated segment.
        EXPECT_GE(s.quantile(1e-15), 0.25);
        EXPECT_LT(s.quantile(1e-15), 0.25 + 1e-12);
        EXPECT_EQ(s.quantile(1), 1);
        if (basis == size_basis::number) {
            EXPECT_DOUBLE_EQ(s.quantile(0.5), 0.5);
            EXPECT_DOUBLE_EQ(s.quantile(0.5 + 1e-12), 0.75 + 0.25e-12 / 0.5);
        }
        for (double q : {0.1, 0.3, 0.6, 0.9}) EXPECT_NEAR(s.cdf(s.quantile(q)), q, 1e-14);
    }
}

TEST(SieveTable, RejectsBadInput) {
    using S = crushprob::sieve_table_size<double>;
    const auto number = size_basis::number;
    EXPECT_INVALID(S({1e-3}, {100}, number), "diameters_m");
    EXPECT_INVALID(S({1e-3, 2e-3, 3e-3}, {0, 100}, number), "percent_passing");
    EXPECT_INVALID(S({1e-3, 2e-3, 2e-3, 4e-3}, {0, 10, 20, 100}, number), "diameters_m[2]");
    EXPECT_INVALID(S({1e-3, 2e-3, 1.5e-3, 4e-3}, {0, 10, 20, 100}, number), "diameters_m[2]");
    EXPECT_INVALID(S({-1e-3, 2e-3, 4e-3}, {0, 10, 100}, number), "diameters_m[0]");
    EXPECT_INVALID(S({0, 2e-3, 4e-3}, {0, 10, 100}, number), "diameters_m[0]");
    EXPECT_INVALID(S({1e-3, nan, 4e-3}, {0, 10, 100}, number), "diameters_m[1]");
    EXPECT_INVALID(S({1e-3, 2e-3, inf}, {0, 10, 100}, number), "diameters_m[2]");
    EXPECT_INVALID(S({1e-3, 2e-3, 3e-3, 4e-3}, {0, nan, 20, 100}, number), "percent_passing[1]");
    EXPECT_INVALID(S({1e-3, 2e-3, 3e-3, 4e-3}, {0, 30, 20, 100}, number), "percent_passing[2]");
    EXPECT_INVALID(S({1e-3, 2e-3, 3e-3, 4e-3}, {5, 10, 20, 100}, size_basis::mass), "percent_passing[0]");
    EXPECT_INVALID(S({1e-3, 2e-3, 3e-3, 4e-3}, {0, 10, 20, 99}, number), "percent_passing[3]");
    EXPECT_INVALID(S({1e-3, 2e-3, 3e-3, 4e-3}, {0, 10, 20, inf}, number), "percent_passing[3]");
    expect_bad_arguments_rejected(table<double>(number));
    expect_bad_arguments_rejected(table<double>(size_basis::mass));
}

// ------------------------------------------------------ truncated lognormal

/// Central: ln R ~ N(ln 1.5 mm, 0.25²) on [1, 2] mm; upper and lower tail:
/// the truncation interval eleven standard deviations away from the mean.
struct lognormal_case {
    double log_mean;
    double log_sd;
};
const std::vector<lognormal_case> lognormal_cases{
    {std::log(1.5e-3), 0.25}, {std::log(1e-4), 0.2}, {std::log(1e-2), 0.2}, {std::log(1.5e-3), 5.0}};

TEST(TruncatedLognormalRadius, MatchesTheDefinition) {
    for (const auto& c : lognormal_cases) {
        const crushprob::truncated_lognormal_radius<double> s(c.log_mean, c.log_sd, 1e-3, 2e-3);
        const crushprob::truncated_lognormal_radius<mp> m(mp(c.log_mean), mp(c.log_sd), mp(1e-3),
                                                          mp(2e-3));
        // The truncated density in R times dR/dI, normalised by its own
        // integral over [Rmin, Rmax] taken by quadrature here.
        const mp mu(c.log_mean);
        const mp sd(c.log_sd);
        auto lognormal_pdf = [&](const mp& r) {
            const mp z = (log(r) - mu) / sd;
            return exp(-z * z / 2) / (r * sd * boost::math::constants::root_two_pi<mp>());
        };
        const mp z_mass = integrate(lognormal_pdf, mp(1e-3), mp(2e-3));
        // (Adaptive Gauss–Kronrod stalls on panels much narrower than 1e-6.)
        for (double i : {0.0, 1e-6, 0.3, 0.5, 0.9, 1.0}) {
            const mp r = mp(1e-3) + mp(i) * mp(1e-3);
            EXPECT_LE(relative_error(s.pdf(i), lognormal_pdf(r) * mp(1e-3) / z_mass), 1e-13)
                << "pdf at " << i << ", log_mean " << c.log_mean;
            if (i > 0) {
                EXPECT_LE(relative_error(s.cdf(i), integrate(lognormal_pdf, mp(1e-3), r) / z_mass), 1e-13)
                    << "cdf at " << i << ", log_mean " << c.log_mean;
            }
        }
        EXPECT_TRUE(s.break_points().empty());
        EXPECT_EQ(s.log_mean(), c.log_mean);
        EXPECT_EQ(s.log_sd(), c.log_sd);
        EXPECT_EQ(m.cdf(mp(1)), 1);
    }
}

TEST(TruncatedLognormalRadius, DoubleAgreesWithFiftyDigitsIntoTheTails) {
    for (const auto& c : lognormal_cases) {
        const crushprob::truncated_lognormal_radius<double> d(c.log_mean, c.log_sd, 1e-3, 2e-3);
        const crushprob::truncated_lognormal_radius<mp> m(mp(c.log_mean), mp(c.log_sd), mp(1e-3),
                                                          mp(2e-3));
        expect_agreement(d, m, index_grid(), probabilities);
        expect_cdf_is_integral(m, {mp(0), mp(1e-6), mp(0.01), mp(0.3), mp(0.7), mp(1)});
        expect_round_trip(d, {1e-12, 1e-5, 0.3, 0.6, 0.999}, {1e-200, 1e-12, 0.2, 0.5, 0.9, 0.99999});
        // The survival is computed as such, accurately up to I = 1.
        for (double i : index_grid())
            EXPECT_LE(relative_error(d.survival(i), m.survival(mp(i))), 1e-13) << "survival at " << i;
        for (double i : {1e-6, 0.3, 0.9, 1 - 1e-6})
            EXPECT_LT(static_cast<double>(abs(m.survival(mp(i)) + m.cdf(mp(i)) - 1)), 1e-45);
    }
}

TEST(SizeModels, LongDoubleAgreesWithFiftyDigits) {
    using ld = long double;
    auto close = [](ld x, const mp& ref) {
        return static_cast<ld>(abs((mp(x) - ref) / ref)) <= 1e-16L;
    };
    const crushprob::truncated_lognormal_radius<ld> t(-6.5L, 0.25L, 1e-3L, 2e-3L);
    const crushprob::truncated_lognormal_radius<mp> tm(mp(-6.5L), mp(0.25L), mp(1e-3L), mp(2e-3L));
    const crushprob::sieve_table_size<ld> st({1e-3L, 2e-3L, 4e-3L}, {0.0L, 30.0L, 100.0L}, size_basis::mass);
    const crushprob::sieve_table_size<mp> stm({mp(1e-3L), mp(2e-3L), mp(4e-3L)}, {mp(0), mp(30), mp(100)},
                                              size_basis::mass);
    for (ld i : {1e-9L, 0.2L, 0.7L}) {
        EXPECT_TRUE(close(t.pdf(i), tm.pdf(mp(i)))) << i;
        EXPECT_TRUE(close(t.cdf(i), tm.cdf(mp(i)))) << i;
        EXPECT_TRUE(close(st.pdf(i), stm.pdf(mp(i)))) << i;
        EXPECT_TRUE(close(st.cdf(i), stm.cdf(mp(i)))) << i;
    }
    for (ld p : {1e-12L, 0.4L, 0.95L}) {
        EXPECT_TRUE(close(t.quantile(p), tm.quantile(mp(p)))) << p;
        EXPECT_TRUE(close(st.quantile(p), stm.quantile(mp(p)))) << p;
    }
    const crushprob::uniform_radius<ld> u(1e-3L, 2e-3L);
    EXPECT_EQ(u.radius(1.0L), 2e-3L);
}

TEST(TruncatedLognormalRadius, RejectsBadInput) {
    using S = crushprob::truncated_lognormal_radius<double>;
    for (double bad : {nan, inf, -inf}) EXPECT_INVALID(S(bad, 0.3, 1e-3, 2e-3), "log_mean");
    for (double bad : {nan, inf, 0.0, -0.3}) EXPECT_INVALID(S(-6.5, bad, 1e-3, 2e-3), "log_sd");
    for (double bad : {nan, inf, 0.0, -1e-3}) EXPECT_INVALID(S(-6.5, 0.3, bad, 2e-3), "r_min");
    for (double bad : {nan, inf, 1e-3, 0.5e-3}) EXPECT_INVALID(S(-6.5, 0.3, 1e-3, bad), "r_max");
    // Zero mass: [1, 2] mm lies 690 standard deviations above the mean.
    EXPECT_INVALID(S(std::log(1e-6), 0.01, 1e-3, 2e-3), "r_max");
    expect_bad_arguments_rejected(S(-6.5, 0.3, 1e-3, 2e-3));
}

}  // namespace
