#ifndef CRUSHPROB_SIZE_TRUNCATED_LOGNORMAL_HPP
#define CRUSHPROB_SIZE_TRUNCATED_LOGNORMAL_HPP

/// \file
/// Lognormal radii truncated to [Rmin, Rmax].

#include <crushprob/core/error.hpp>
#include <crushprob/size/detail/invert_cdf.hpp>
#include <crushprob/size/detail/normal.hpp>
#include <crushprob/size/detail/radius_span.hpp>

#include <boost/math/constants/constants.hpp>
#include <boost/math/special_functions/erf.hpp>
#include <boost/math/special_functions/fpclassify.hpp>
#include <boost/math/special_functions/log1p.hpp>

#include <cmath>
#include <vector>

namespace crushprob {

/// ln(R / 1 m) ~ Normal(μ, s²) conditioned on Rmin <= R <= Rmax.
///
/// With z(R) = (ln R - μ)/s, a = z(Rmin), b = z(Rmax) and Z = P(a < z < b):
/// k(I) = (Rmax - Rmin) φ(z)/(s R Z), cdf(I) = P(a < z < z(R))/Z. The interval
/// probabilities come from detail::std_normal_between, exact in either normal
/// tail (erfc forms) and near the truncation points, where z(R) - a is taken
/// as log1p((R - Rmin)/Rmin)/s rather than as a difference.
template <class Real>
class truncated_lognormal_radius {
public:
    using real_type = Real;

    /// \param log_mean μ, finite
    /// \param log_sd   s > 0
    /// \param r_min    Rmin > 0 [m], finite
    /// \param r_max    Rmax > Rmin [m], finite
    /// \throws invalid_parameter also when [Rmin, Rmax] carries no probability
    ///         representable in Real (naming 'r_max')
    truncated_lognormal_radius(Real log_mean, Real log_sd, Real r_min, Real r_max)
        : log_mean_(log_mean), log_sd_(log_sd), span_(r_min, r_max) {
        using std::log;
        detail::require_finite(model, "log_mean", log_mean_);
        detail::require_positive(model, "log_sd", log_sd_);
        detail::require_positive(model, "r_min", r_min);
        detail::require_ordered(model, "r_min", r_min, "r_max", r_max);
        a_ = (log(r_min) - log_mean_) / log_sd_;
        mass_ = detail::std_normal_between(a_, index_gap(Real(1)));
        if (!(mass_ > 0) || !(boost::math::isfinite)(mass_))
            detail::throw_invalid(model, "r_max",
                                  "must leave [r_min, r_max] a positive probability under "
                                  "log_mean, log_sd (zero mass)",
                                  detail::format_value(r_max));
    }

    /// Rmin [m].
    Real radius_min() const { return span_.r_min(); }
    /// Rmax [m].
    Real radius_max() const { return span_.r_max(); }
    /// R(I) [m]. \param index I in [0, 1]
    Real radius(const Real& index) const { return span_.radius(model, index); }
    /// I(R). \param radius R in [Rmin, Rmax] [m]
    Real index(const Real& radius) const { return span_.index(model, radius); }

    /// k(I), the density in I (Jacobian Rmax - Rmin); 0 outside [0, 1].
    Real pdf(const Real& index) const {
        detail::require_index_argument(model, index);
        if (index < 0 || index > 1) return Real(0);
        const Real r = span_.radius(model, index);
        const Real z = a_ + index_gap(index);
        return span_.width() * detail::std_normal_pdf(z) / (log_sd_ * r * mass_);
    }
    /// P(I_R <= I); 0 below 0, 1 above 1.
    Real cdf(const Real& index) const {
        detail::require_index_argument(model, index);
        if (!(index > 0)) return Real(0);
        if (!(index < 1)) return Real(1);
        return detail::std_normal_between(a_, index_gap(index)) / mass_;
    }
    /// I with cdf(I) = p: the closed form z = Φ⁻¹(Φ(a) + pZ) through erfc⁻¹
    /// (from the upper tail when a > 0) as the start, polished by Newton on
    /// the accurate cdf, since the closed form alone rounds away small
    /// P(a < z < z(R)). \param p in [0, 1]
    Real quantile(const Real& p) const {
        using std::exp;
        detail::require_size_probability(model, p);
        if (p == 0) return Real(0);
        if (p == 1) return Real(1);
        const Real r2 = boost::math::constants::root_two<Real>();
        Real z = a_;
        if (a_ > 0) {
            const Real tail = detail::std_normal_survival(a_) - p * mass_;
            if (tail > 0 && tail < 1) z = r2 * boost::math::erfc_inv(2 * tail);
        } else {
            const Real below = detail::std_normal_cdf(a_) + p * mass_;
            if (below > 0 && below < 1) z = -r2 * boost::math::erfc_inv(2 * below);
        }
        const Real guess = (exp(log_mean_ + log_sd_ * z) - span_.r_min()) / span_.width();
        auto cdf_of = [this](const Real& i) { return cdf(i); };
        auto pdf_of = [this](const Real& i) { return pdf(i); };
        return detail::invert_index_cdf(model, cdf_of, pdf_of, p, guess);
    }
    /// No interior kinks: an empty list.
    std::vector<Real> break_points() const { return {}; }

    /// μ.
    Real log_mean() const { return log_mean_; }
    /// s.
    Real log_sd() const { return log_sd_; }

private:
    static constexpr const char* model = "truncated_lognormal_radius";

    /// z(R(I)) - z(Rmin) = ln(1 + I (Rmax - Rmin)/Rmin)/s. Built from I, not
    /// from R(I): near Rmin the rounding of R would swamp R - Rmin.
    Real index_gap(const Real& index) const {
        return boost::math::log1p(index * span_.width() / span_.r_min()) / log_sd_;
    }

    Real log_mean_;
    Real log_sd_;
    detail::radius_span<Real> span_;
    Real a_ = 0;
    Real mass_ = 0;
};

}  // namespace crushprob

#endif
