#ifndef CRUSHPROB_PAPER_HPP
#define CRUSHPROB_PAPER_HPP

/// \file
/// The models of Marketos & Bolton (2007) with the paper's printed constants,
/// in one place: every example, test and benchmark that means "the paper's
/// Eq. N" builds it here instead of retyping its numbers.
///
/// Each factory is templated on Real (and on Digits: paper::printed or
/// paper::as_double, see there). The constants are the printed decimals
/// themselves at every precision: a double or long double gets the nearest
/// value of its type, any other Real (e.g. boost::multiprecision::
/// cpp_bin_float_50) is constructed from the decimal string, so a 50-digit
/// instantiation is the printed number and not the double nearest to it.
/// Provenance (equation or section of the paper) is given at each factory;
/// shared/paper/NOTES.md lists what the printed values give when evaluated.

#include <crushprob/force/exponential_tail.hpp>
#include <crushprob/force/power_exponential.hpp>
#include <crushprob/force/two_regime.hpp>
#include <crushprob/probability.hpp>
#include <crushprob/size/uniform_radius.hpp>
#include <crushprob/strength/characteristic_stress.hpp>
#include <crushprob/strength/power_law.hpp>

#include <type_traits>

namespace crushprob {
namespace paper {
/// How a factory makes Real of a printed constant: the decimal itself at every
/// precision (the paper's number; the default).
struct printed {};
/// ... or the double nearest to the decimal, converted exactly to Real: the
/// problem a double evaluation solves, posed in Real. A test that compares a
/// double result with a 50-digit one needs this, else it measures the rounding
/// of the constants: a double differs from its decimal by up to ε/2, which P
/// carries multiplied by its condition (βΦ/F̄ reaches 60 in Eq. 8).
struct as_double {};
}  // namespace paper

namespace detail {

/// A printed constant as Real: with paper::as_double the double literal, else the
/// double or long double literal for the built-in types (no rounding through
/// another type), the decimal string for any other Real.
template <class Real, class Digits = paper::printed>
Real paper_constant(double as_double, long double as_long_double, const char* digits) {
    if constexpr (std::is_same_v<Digits, paper::as_double>) {
        return Real(as_double);
    } else if constexpr (std::is_same_v<Real, double>) {
        return as_double;
    } else if constexpr (std::is_same_v<Real, long double>) {
        return as_long_double;
    } else if constexpr (std::is_floating_point_v<Real>) {
        return static_cast<Real>(as_long_double);
    } else {
        return Real(digits);
    }
}
}  // namespace detail

namespace paper {

/// \cond INTERNAL
// One spelling of each constant gives all three forms (x, xL, "x"); undefined at the end of the file.
#define CRUSHPROB_PAPER_PRINTED(x) ::crushprob::detail::paper_constant<Real, Digits>(x, x##L, #x)
/// \endcond

/// Eq. 1, the pdf of the per-particle maximum normal force f = F/F̄ fitted to
/// the paper's Fig. 2: g(f) = (f + a)^b e^{−cf−d}, a = 2.6, b = 53, c = 15, d = 54.
///
/// As printed it has mass 0.39979 over f ≥ 0 (shared/paper/NOTES.md): d is off
/// by ln 0.39979. This is the printed form; call normalised() for mass one.
template <class Real = double, class Digits = printed>
power_exponential_force<Real> eq1_force() {
    return {CRUSHPROB_PAPER_PRINTED(2.6), CRUSHPROB_PAPER_PRINTED(53.0), CRUSHPROB_PAPER_PRINTED(15.0),
            CRUSHPROB_PAPER_PRINTED(54.0)};
}

/// Eq. 2, the exponential tail of the same pdf: g(f) = α e^{−βf} for f > 2,
/// α = 247, β = 3.77 (α relative to all particles; mass 0.0348 above f = 2).
/// Valid only above f_min = 2, which the model carries.
template <class Real = double, class Digits = printed>
exponential_tail_force<Real> eq2_force() {
    return {CRUSHPROB_PAPER_PRINTED(247.0), CRUSHPROB_PAPER_PRINTED(3.77), CRUSHPROB_PAPER_PRINTED(2.0)};
}

/// Eq. 3, the strength pdf of the size-independent case: h(Φ) = 0.0395 Φ^{−1/2}
/// on [160, 640] N (mass 0.99928 as printed). Eq. 9 derives it from Φ = σD² with
/// D uniform in [2, 4] mm and σ = 40 MPa.
template <class Real = double, class Digits = printed>
power_law_strength<Real> eq3_strength() {
    return {CRUSHPROB_PAPER_PRINTED(0.0395), CRUSHPROB_PAPER_PRINTED(-0.5), CRUSHPROB_PAPER_PRINTED(160.0),
            CRUSHPROB_PAPER_PRINTED(640.0)};
}

/// Eq. 11, the size-conditional max-force pdf G(f, I_R) fitted to Fig. 8: with
/// u = f cos θ + I_R sin θ, a Gaussian A1/(σ√2π) e^{−(u−μ)²/2σ²} for u ≤ 0.9 and
/// A2 e^{B2 u} above; A1 = 0.74, μ = 0.40, σ = 0.34, A2 = 20.3, B2 = −4.67,
/// θ = −41.6°, u_break = 0.9. Joint mass 0.9768 over I_R ∈ [0, 1] as printed.
template <class Real = double, class Digits = printed>
two_regime_force<Real> eq11_force() {
    return {CRUSHPROB_PAPER_PRINTED(0.74), CRUSHPROB_PAPER_PRINTED(0.40), CRUSHPROB_PAPER_PRINTED(0.34),
            CRUSHPROB_PAPER_PRINTED(20.3), CRUSHPROB_PAPER_PRINTED(-4.67), CRUSHPROB_PAPER_PRINTED(-41.6),
            CRUSHPROB_PAPER_PRINTED(0.9)};
}

/// Eq. 14, the deterministic strength of the size-dependent case: Φ_crush = 4σR²
/// with the characteristic stress σ = 40 MPa (40e6 Pa).
template <class Real = double, class Digits = printed>
characteristic_stress_strength<Real> eq14_strength() {
    return characteristic_stress_strength<Real>(CRUSHPROB_PAPER_PRINTED(40e6));
}

/// The DEM sample's radii (Section 2, Table 1): uniform in [1, 2] mm, in metres.
/// Its radius index I_R (Eq. 10) is uniform on [0, 1], the k(I_R) = 1 of Eq. 15.
template <class Real = double, class Digits = printed>
uniform_radius<Real> dem_radii() {
    return {CRUSHPROB_PAPER_PRINTED(1e-3), CRUSHPROB_PAPER_PRINTED(2e-3)};
}

/// Eq. 7: Eq. 6 with the printed Eq. 1 and Eq. 3.
template <class Real = double, class Digits = printed>
auto eq7_scene() {
    return make_scene(eq1_force<Real, Digits>(), eq3_strength<Real, Digits>());
}

/// Eq. 8: Eq. 6 with Eq. 2 and Eq. 3 (outside Eq. 2's domain once F̄ > 80 N; the
/// result's flags say so).
template <class Real = double, class Digits = printed>
auto eq8_scene() {
    return make_scene(eq2_force<Real, Digits>(), eq3_strength<Real, Digits>());
}

/// Eq. 15: Eq. 13 with Eq. 11, Eq. 14's strength and the DEM sample's uniform radii.
template <class Real = double, class Digits = printed>
auto eq15_scene() {
    return make_scene(eq11_force<Real, Digits>(), eq14_strength<Real, Digits>(), dem_radii<Real, Digits>());
}

#undef CRUSHPROB_PAPER_PRINTED

}  // namespace paper
}  // namespace crushprob

#endif
