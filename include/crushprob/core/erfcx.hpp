#ifndef CRUSHPROB_CORE_ERFCX_HPP
#define CRUSHPROB_CORE_ERFCX_HPP

/// \file
/// The scaled complementary error function erfcx(x) = e^{x²} erfc(x) in double,
/// and erfc(x) = e^{−x²} erfcx(x) from it, for the closed forms of Eqs. 7, 8 and
/// 15 and the survival of Eq. 11's Gaussian regime.
///
/// The C library has no erfcx, and its erfc takes two exponentials above
/// |x| = 1.25; Eq. 15's closed-form pieces took e^{a²} erfc(a), three
/// exponentials, for what is one smooth function. Here erfcx is a polynomial of
/// degree 8 on one of 32 intervals of t = 4/(4 + x) (a table written by
/// scripts/generate_erfcx_table.cpp, derivation in docs/theory.md § 5): one
/// division and a dozen multiplications and additions, within 0.9ε of 50
/// digits (tests/unit/test_erfcx.cpp). erfc above 1.25 is then one exponential
/// of −x², with x² split exactly so that the exponential's argument is not
/// rounded.

#include <crushprob/core/detail/erfcx_table.hpp>

#include <boost/math/constants/constants.hpp>
#include <boost/math/tools/precision.hpp>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <type_traits>

namespace crushprob {
namespace detail {

/// x² = high + low to within 2^{−106} x², high within 2ε x² of x² and |low|
/// below that, for |x| < 1e150 (the squares finite): x is split into 26 leading
/// bits and the rest, whose products are exact, so neither an FMA nor the
/// compiler contracting one changes the result.
struct exact_square {
    double high, low;

    explicit exact_square(double x) {
        std::uint64_t bits;
        std::memcpy(&bits, &x, sizeof bits);
        bits &= ~((std::uint64_t(1) << 27) - 1);
        double lead;
        std::memcpy(&lead, &bits, sizeof lead);
        const double rest = x - lead;
        const double lead_square = lead * lead, cross = 2 * lead * rest;
        high = lead_square + cross;
        // Fast2Sum (|lead²| ≥ |cross|): the rounding of high, then rest² below it.
        low = (lead_square - high) + cross + rest * rest;
    }
};

/// y − a² for a = √y rounded to double, y in double or in its working precision
/// (long double): with a² split exactly, the difference is formed in y's type
/// and rounded once. In double y − high is exact (Sterbenz: high is within a
/// factor two of y), so no x87 arithmetic is needed there.
template <class Y>
double square_root_gap(const Y& y, double a) {
    static_assert(std::is_same_v<Y, double> || std::is_same_v<Y, long double>,
                  "square_root_gap: y is a double or a long double");
    const exact_square square(a);
    return static_cast<double>((y - static_cast<Y>(square.high)) - static_cast<Y>(square.low));
}

/// Σ_k (−1)^k (2k−1)!!/(2x²)^k, the asymptotic series of √π x erfcx(x), from
/// x² = `x_squared`: its terms fall until k ≈ x², and it is summed until a term
/// is below ε/16 of the sum (8 terms at x = 26 in double).
template <class T>
T erfcx_asymptotic_sum(const T& x_squared) {
    using std::abs;
    const T step = 1 / (2 * x_squared);
    T term = 1, sum = 1;
    for (int k = 1; k < 200; ++k) {
        term *= -T(2 * k - 1) * step;
        sum += term;
        if (abs(term) < boost::math::tools::epsilon<T>() / 16 * sum) break;
    }
    return sum;
}

/// erfcx(x) = e^{x²} erfc(x) for x ≥ 0 (NaN for NaN, 0 at +∞); below 26 by the
/// table, above by the asymptotic series (1/(x√π)) Σ (−1)^k (2k−1)!!/(2x²)^k.
inline double erfcx_nonnegative(double x) {
    if (!(x < erfcx_table::x_end))
        return erfcx_asymptotic_sum(x * x) * boost::math::constants::one_div_root_pi<double>() / x;
    constexpr double t_low = 4 / (4 + erfcx_table::x_end);
    constexpr double per_unit_t = erfcx_table::intervals / (1 - t_low);
    const double t = 4 / (4 + x);
    // The index may land one off at an interval's edge: s is then past ±1 by an
    // ε or so, where the neighbouring polynomial is as good.
    int index = static_cast<int>((t - t_low) * per_unit_t);
    if (index > erfcx_table::intervals - 1) index = erfcx_table::intervals - 1;
    const erfcx_table::piece& piece = erfcx_table::pieces[index];
    const double s = (piece.centre - x) * piece.scale * t;
    // c0 + s (c1 + s q): the last two steps by Horner's rule, which keeps the
    // rounding of the two leading terms, and q = c2 + … + c8 s⁶ by Estrin's scheme
    // (pairs, then s², s⁴) in three dependent steps where Horner's rule takes six;
    // Estrin's throughout measured 1.7ε against 0.9ε (test_erfcx.cpp).
    static_assert(erfcx_table::degree == 8, "the scheme below is written out for degree 8");
    const double* c = piece.coefficient;
    const double s2 = s * s, s4 = s2 * s2;
    const double q = (c[2] + c[3] * s) + (c[4] + c[5] * s) * s2 + ((c[6] + c[7] * s) + c[8] * s2) * s4;
    return c[0] + s * (c[1] + s * q);
}

/// erfc(x) in double: the C library's for |x| < 1.25 (a polynomial there) and
/// where the result leaves the normal range, e^{−x²} erfcx(|x|) otherwise, with
/// x² exact: e^{−high} (1 − low). Within a few ε of 50 digits (test_erfcx.cpp).
inline double erfc_by_erfcx(double x) {
    const double magnitude = std::fabs(x);
    if (!(magnitude >= 1.25) || magnitude >= erfcx_table::x_end) return std::erfc(x);
    const exact_square square(magnitude);
    const double tail = std::exp(-square.high) * (1 - square.low) * erfcx_nonnegative(magnitude);
    return x > 0 ? tail : 2 - tail;
}

}  // namespace detail
}  // namespace crushprob

#endif  // CRUSHPROB_CORE_ERFCX_HPP
