#ifndef CRUSHPROB_SIZE_TRUNCATED_LOGNORMAL_HPP
#define CRUSHPROB_SIZE_TRUNCATED_LOGNORMAL_HPP

/// \file
/// Lognormal radii truncated to [Rmin, Rmax].

#include <crushprob/core/error.hpp>
#include <crushprob/size/detail/invert_cdf.hpp>
#include <crushprob/size/detail/normal.hpp>
#include <crushprob/size/detail/radius_span.hpp>
#include <crushprob/core/working_precision.hpp>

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
/// probabilities come from detail::std_normal_between (in long double for a
/// double model, so that Z and P may underflow double), exact in either normal
/// tail (erfc forms) and near the truncation points, where z(R) - a is taken
/// as log1p((R - Rmin)/Rmin)/s rather than as a difference.
template <class Real>
class truncated_lognormal_radius : public detail::radius_span<Real> {
public:
    /// The floating-point type of arguments and results.
    using real_type = Real;

    /// \param log_mean μ, finite
    /// \param log_sd   s > 0
    /// \param r_min    Rmin > 0 [m], finite
    /// \param r_max    Rmax > Rmin [m], finite
    /// \throws invalid_parameter also when [Rmin, Rmax] carries no probability
    ///         representable in Real (naming 'r_max')
    truncated_lognormal_radius(Real log_mean, Real log_sd, Real r_min, Real r_max)
        : detail::radius_span<Real>(model, r_min, r_max), log_mean_(log_mean), log_sd_(log_sd) {
        using std::log;
        detail::require_finite(model, "log_mean", log_mean_);
        detail::require_positive(model, "log_sd", log_sd_);
        detail::require_positive(model, "r_min", r_min);
        detail::require_ordered(model, "r_min", r_min, "r_max", r_max);
        a_ = (log(W(r_min)) - W(log_mean_)) / W(log_sd_);
        const W full_gap = index_gap(Real(1));
        b_ = a_ + full_gap;
        mass_ = detail::std_normal_between(a_, full_gap);
        if (!(mass_ > 0) || !(boost::math::isfinite)(mass_))
            detail::throw_invalid(model, "r_max",
                                  "must leave [r_min, r_max] a positive probability under "
                                  "log_mean, log_sd (zero mass)",
                                  detail::format_value(r_max));
    }

    // radius_min(), radius_max(), radius(I), index(R): from detail::radius_span.

    /// k(I), the density in I (Jacobian Rmax - Rmin); 0 outside [0, 1].
    Real pdf(const Real& index) const {
        detail::require_index_argument(model, index);
        if (index < 0 || index > 1) return Real(0);
        const W r(this->radius(index));
        const W z = a_ + index_gap(index);
        return Real(W(this->radius_width()) * detail::std_normal_pdf(z) / (W(log_sd_) * r * mass_));
    }
    /// P(I_R <= I); 0 below 0, 1 above 1.
    Real cdf(const Real& index) const {
        detail::require_index_argument(model, index);
        if (!(index > 0)) return Real(0);
        if (!(index < 1)) return Real(1);
        return Real(detail::std_normal_between(a_, index_gap(index)) / mass_);
    }
    /// P(I_R > I), computed as such: near I = 1 it keeps the digits that
    /// 1 - cdf loses; 1 below 0, 0 above 1.
    Real survival(const Real& index) const {
        detail::require_index_argument(model, index);
        if (!(index > 0)) return Real(1);
        if (!(index < 1)) return Real(0);
        const W gap = top_gap(index);
        return Real(detail::std_normal_between(b_ - gap, gap) / mass_);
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
        const W r2 = boost::math::constants::root_two<W>();
        W z = a_;
        if (a_ > 0) {
            const W tail = detail::std_normal_survival(a_) - W(p) * mass_;
            if (tail > 0 && tail < 1) z = r2 * boost::math::erfc_inv(2 * tail);
        } else {
            const W below = detail::std_normal_cdf(a_) + W(p) * mass_;
            if (below > 0 && below < 1) z = -r2 * boost::math::erfc_inv(2 * below);
        }
        Real guess = Real((exp(W(log_mean_) + W(log_sd_) * z) - W(this->radius_min())) / W(this->radius_width()));
        // Where p·Z is lost against Φ(a) the closed form says "Rmin"; there the
        // cdf is linear to within I·k'(0)/k(0), and Newton needs a start on the
        // right scale (bisection towards 1e-300 would take a thousand steps).
        const Real linear = p / pdf(Real(0));
        if (linear < Real(1e-4) || !(guess > 0)) guess = linear;
        auto pdf_of = [this](const Real& i) { return pdf(i); };
        if (p > Real(0.5)) {
            // 1 - p is exact here; solving on the survival keeps the upper tail.
            const Real q = 1 - p;
            auto residual = [this, &q](const Real& i) { return q - survival(i); };
            return detail::invert_index_cdf(model, residual, pdf_of, p, guess);
        }
        auto residual = [this, &p](const Real& i) { return cdf(i) - p; };
        return detail::invert_index_cdf(model, residual, pdf_of, p, guess);
    }
    /// No interior kinks: an empty list.
    std::vector<Real> break_points() const { return {}; }

    /// μ.
    Real log_mean() const { return log_mean_; }
    /// s.
    Real log_sd() const { return log_sd_; }

private:
    static constexpr const char* model = "truncated_lognormal_radius";
    using W = detail::working_precision_t<Real>;

    /// z(R(I)) - z(Rmin) = ln(1 + I (Rmax - Rmin)/Rmin)/s. Built from I, not
    /// from R(I): near Rmin the rounding of R would swamp R - Rmin.
    W index_gap(const Real& index) const {
        return boost::math::log1p(W(index) * W(this->radius_width()) / W(this->radius_min())) / W(log_sd_);
    }

    /// z(Rmax) - z(R(I)) = ln(1 + (1 - I)(Rmax - Rmin)/R)/s, from 1 - I for
    /// the same reason near Rmax.
    W top_gap(const Real& index) const {
        const W r(this->radius(index));
        return boost::math::log1p((1 - W(index)) * W(this->radius_width()) / r) / W(log_sd_);
    }

    Real log_mean_;
    Real log_sd_;
    W a_ = 0;      // z(Rmin)
    W b_ = 0;      // z(Rmax)
    W mass_ = 0;   // Z = P(z(Rmin) < z < z(Rmax))
};

}  // namespace crushprob

#endif
