#ifndef CRUSHPROB_STRENGTH_CHARACTERISTIC_STRESS_HPP
#define CRUSHPROB_STRENGTH_CHARACTERISTIC_STRESS_HPP

/// \file
/// Deterministic strength from a characteristic stress (Eq. 14):
/// Φ = σ D² = 4σR².

#include <crushprob/core/error.hpp>
#include <crushprob/strength/dependence.hpp>
#include <crushprob/strength/detail/checks.hpp>

namespace crushprob {

/// Every grain of radius R crushes at Φ(R) = 4σR²: the limiting contact force
/// divided by the squared diameter is the same σ for all grains.
template <class Real>
class characteristic_stress_strength {
public:
    /// The floating-point type of arguments and results.
    using real_type = Real;
    /// strength_dependence::deterministic_given_radius: Φ(R) has no randomness once R is known.
    static constexpr strength_dependence dependence =
        strength_dependence::deterministic_given_radius;

    /// \param sigma σ > 0 [Pa] (the paper uses 40 MPa)
    explicit characteristic_stress_strength(Real sigma) : sigma_(sigma) {
        detail::require_positive(model, "sigma", sigma_);
    }

    /// Φ(R) = 4σR² [N]. \param radius R [m], 0 < R < ∞
    Real strength(const Real& radius) const {
        detail::require_radius_argument(model, radius);
        return 4 * sigma_ * radius * radius;
    }

    /// σ [Pa].
    Real sigma() const { return sigma_; }

private:
    static constexpr const char* model = "characteristic_stress_strength";
    Real sigma_;
};

}  // namespace crushprob

#endif
