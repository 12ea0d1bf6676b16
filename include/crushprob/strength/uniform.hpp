#ifndef CRUSHPROB_STRENGTH_UNIFORM_HPP
#define CRUSHPROB_STRENGTH_UNIFORM_HPP

/// \file
/// Uniform strength on [Φmin, Φmax], independent of size.

#include <crushprob/core/error.hpp>
#include <crushprob/strength/dependence.hpp>
#include <crushprob/strength/detail/checks.hpp>

namespace crushprob {

/// h(Φ) = 1/(max - min) on [min, max] [N]; mass 1.
template <class Real>
class uniform_strength {
public:
    /// The floating-point type of arguments and results.
    using real_type = Real;
    /// strength_dependence::none: h(Φ) is the same for every grain size.
    static constexpr strength_dependence dependence = strength_dependence::none;

    /// \param min Φmin >= 0 [N], finite
    /// \param max Φmax > min [N], finite
    uniform_strength(Real min, Real max) : min_(min), max_(max) {
        detail::require_non_negative(model, "min", min_);
        detail::require_ordered(model, "min", min_, "max", max_);
    }

    /// 1/(max - min) [1/N] inside the support, 0 outside.
    Real pdf(const Real& phi) const {
        detail::require_strength_argument(model, phi);
        if (phi < min_ || phi > max_) return Real(0);
        return 1 / (max_ - min_);
    }
    /// (Φ - min)/(max - min).
    Real cdf(const Real& phi) const {
        detail::require_strength_argument(model, phi);
        if (!(phi > min_)) return Real(0);
        if (!(phi < max_)) return Real(1);
        return (phi - min_) / (max_ - min_);
    }
    /// (max - Φ)/(max - min): max - Φ is exact near max, 1 - cdf is not.
    Real survival(const Real& phi) const {
        detail::require_strength_argument(model, phi);
        if (!(phi > min_)) return Real(1);
        if (!(phi < max_)) return Real(0);
        return (max_ - phi) / (max_ - min_);
    }
    /// min + p (max - min) [N], written from the nearer end so that both
    /// quantile(0) = min and quantile(1) = max hold exactly. \param p in [0, 1]
    Real quantile(const Real& p) const {
        detail::require_probability(model, p);
        if (p <= Real(0.5)) return min_ + p * (max_ - min_);
        return max_ - (1 - p) * (max_ - min_);
    }

    /// Φmin [N].
    Real lower() const { return min_; }
    /// Φmax [N].
    Real upper() const { return max_; }
    /// Exactly 1.
    Real mass() const { return Real(1); }
    /// Already normalised: a copy.
    uniform_strength normalised() const { return *this; }

private:
    static constexpr const char* model = "uniform_strength";
    Real min_;
    Real max_;
};

}  // namespace crushprob

#endif
