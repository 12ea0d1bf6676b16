// Writes include/crushprob/core/detail/erfcx_table.hpp, the coefficients of the
// double-precision erfcx of core/erfcx.hpp (derivation: docs/theory.md § 5):
//   g++ -std=c++17 -O2 scripts/generate_erfcx_table.cpp -o generate_erfcx_table
//   ./generate_erfcx_table > include/crushprob/core/detail/erfcx_table.hpp
// The test erfcx_table_is_generated rebuilds this program and compares its output
// with the committed header, so the table cannot drift from its generator.
//
// erfcx(x) = e^{x²} erfc(x) on 0 ≤ x < 26, in t = 4/(4 + x) ∈ (2/15, 1], is
// smooth and free of the 1/x tail that makes polynomials in x slow to converge.
// That range of t is cut into equal intervals; on each, erfcx is interpolated in
// 50 digits at the Chebyshev points of the local variable
//   s = (x_c − x) · m · t,   x_c the interval's centre in x and m = 1/((4 + x_c) h),
// h the half-width in t, which equals (t − t_c)/h exactly: computed this way s
// carries a few ε of itself, where (t − t_c)/h would carry the rounding of t,
// 4ε near x = 0 (erfcx'(0) = −2/√π). x_c and m are rounded to double first and
// the interpolation uses the rounded values, so the polynomial is in the s that
// the double code computes. The Chebyshev interpolant is then written in powers
// of s (degree 8, coefficients decaying) for Horner's rule.

#include <boost/math/constants/constants.hpp>
#include <boost/math/special_functions/erf.hpp>
#include <boost/multiprecision/cpp_bin_float.hpp>

#include <cstdio>
#include <vector>

namespace {

using Exact = boost::multiprecision::cpp_bin_float_50;

constexpr int intervals = 32;
constexpr int degree = 8;
constexpr double x_end = 26;

Exact exact_erfcx(const Exact& x) { return exp(x * x) * boost::math::erfc(x); }

/// Chebyshev series c_m T_m(s) of f at the n Chebyshev points, as powers of s.
std::vector<Exact> powers_of_s(const std::vector<Exact>& values) {
    const Exact pi = boost::math::constants::pi<Exact>();
    const int n = static_cast<int>(values.size());
    std::vector<Exact> chebyshev(n);
    for (int m = 0; m < n; ++m) {
        Exact sum = 0;
        for (int j = 0; j < n; ++j) sum += values[j] * cos(pi * m * (j + Exact(0.5)) / n);
        chebyshev[m] = (m == 0 ? 1 : 2) * sum / n;
    }
    // T_{m+1} = 2 s T_m − T_{m−1}, as coefficient vectors of powers of s.
    std::vector<Exact> powers(n, Exact(0)), previous(n, Exact(0)), current(n, Exact(0));
    previous[0] = 1;
    powers[0] = chebyshev[0];
    if (n > 1) {
        current[1] = 1;
        powers[1] = chebyshev[1];
    }
    for (int m = 2; m < n; ++m) {
        std::vector<Exact> next(n, Exact(0));
        for (int i = 0; i < n; ++i) next[i] = -previous[i] + (i > 0 ? 2 * current[i - 1] : Exact(0));
        for (int i = 0; i < n; ++i) powers[i] += chebyshev[m] * next[i];
        previous = current;
        current = next;
    }
    return powers;
}

}  // namespace

int main() {
    const Exact pi = boost::math::constants::pi<Exact>();
    const Exact t_low = 4 / (4 + Exact(x_end));
    std::printf("#ifndef CRUSHPROB_CORE_DETAIL_ERFCX_TABLE_HPP\n#define CRUSHPROB_CORE_DETAIL_ERFCX_TABLE_HPP\n\n");
    std::printf("/// \\file\n/// Written by scripts/generate_erfcx_table.cpp; do not edit. The pieces of\n");
    std::printf("/// erfcx on 0 ≤ x < %g in t = 4/(4 + x) (core/erfcx.hpp, docs/theory.md § 5).\n\n", x_end);
    std::printf("namespace crushprob {\nnamespace detail {\nnamespace erfcx_table {\n\n");
    std::printf("/// The interval of t = 4/(4 + x) ≥ 4/(4 + x_end) that x falls in.\n");
    std::printf("inline constexpr double x_end = %.17g;\n", x_end);
    std::printf("inline constexpr int intervals = %d;\ninline constexpr int degree = %d;\n\n", intervals, degree);
    std::printf("/// erfcx(x) = Σ_k coefficient[k] s^k, s = (centre − x) · scale · t.\n");
    std::printf("struct piece {\n    double centre, scale;\n    double coefficient[degree + 1];\n};\n\n");
    std::printf("inline constexpr piece pieces[intervals] = {\n");
    for (int k = 0; k < intervals; ++k) {
        const Exact a = t_low + (1 - t_low) * k / intervals, b = t_low + (1 - t_low) * (k + 1) / intervals;
        const Exact half = (b - a) / 2;
        const double centre = static_cast<double>(4 / ((a + b) / 2) - 4);
        const double scale = static_cast<double>(1 / ((4 + Exact(centre)) * half));
        // s (4 + x) = 4 m (x_c − x), solved for x at each Chebyshev point s.
        const Exact four_m = 4 * Exact(scale);
        std::vector<Exact> values(degree + 1);
        for (int j = 0; j <= degree; ++j) {
            const Exact s = cos(pi * (j + Exact(0.5)) / (degree + 1));
            values[j] = exact_erfcx((four_m * Exact(centre) - 4 * s) / (s + four_m));
        }
        const std::vector<Exact> powers = powers_of_s(values);
        std::printf("    {%.17g, %.17g, {", centre, scale);
        for (int i = 0; i <= degree; ++i) std::printf("%s%.17g", i ? ", " : "", static_cast<double>(powers[i]));
        std::printf("}},\n");
    }
    std::printf("};\n\n}  // namespace erfcx_table\n}  // namespace detail\n}  // namespace crushprob\n\n");
    std::printf("#endif  // CRUSHPROB_CORE_DETAIL_ERFCX_TABLE_HPP\n");
    return 0;
}
