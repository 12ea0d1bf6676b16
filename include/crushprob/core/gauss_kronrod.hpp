#ifndef CRUSHPROB_CORE_GAUSS_KRONROD_HPP
#define CRUSHPROB_CORE_GAUSS_KRONROD_HPP

/// \file
/// Globally adaptive Gauss–Kronrod quadrature on a fixed-capacity set of
/// panels: no heap allocation per integral, node tables built once per real
/// type, and pieces (split at kinks, graded towards a decaying end) added by
/// the caller before the refinement.
///
/// The error of a panel is |K − G|, the difference of the Kronrod rule and its
/// embedded Gauss rule, taken raw: it measures the error of the Gauss result,
/// so it bounds the error of the Kronrod result that is returned by a wide
/// margin on smooth integrands (QUADPACK's rescaled estimate is smaller, and
/// can fall below the true error).

#include <crushprob/core/compensated_sum.hpp>

#include <boost/math/quadrature/gauss.hpp>
#include <boost/math/quadrature/gauss_kronrod.hpp>
#include <boost/math/tools/precision.hpp>

#include <array>
#include <cmath>
#include <cstddef>
#include <type_traits>
#include <utility>

namespace crushprob {
namespace detail {

/// The N-point Kronrod rule on [−1, 1] with the weights of its embedded
/// (N−1)/2-point Gauss rule (zero at the Kronrod-only nodes), unfolded from
/// Boost.Math's half tables once per real type, its nodes in ascending order:
/// a function that rises across a panel rises along them (the Eq. 13 node
/// loops split there between two forms of the Weibull cdf).
template <class Real, unsigned N>
struct kronrod_rule {
    std::array<Real, N> node{}, kronrod{}, gauss{};

    static const kronrod_rule& get() {
        static const kronrod_rule rule;
        return rule;
    }

private:
    // Boost tabulates orders 15, 21, 31, 41, 51 and 61 correctly rounded and
    // computes the others at first use in the type it is given, a few ulp off in
    // double (17 ulp for a 19-point weight); those are computed in long double
    // and rounded.
    static constexpr bool tabulated = N == 15 || N == 21 || N == 31 || N == 41 || N == 51 || N == 61;
    using source_real = std::conditional_t<!tabulated && (std::is_same_v<Real, double> || std::is_same_v<Real, float>),
                                           long double, Real>;

    kronrod_rule() {
        using gk = boost::math::quadrature::gauss_kronrod<source_real, N>;
        using g = boost::math::quadrature::gauss<source_real, (N - 1) / 2>;
        const auto& x = gk::abscissa();
        const auto& wk = gk::weights();
        const auto& wg = g::weights();
        // Boost's half tables run from x[0] = 0 outwards, so node k of the
        // ascending rule is −x[h − k] left of the centre h and x[k − h] right of
        // it; the Gauss nodes are the even i when the Gauss order is odd and the
        // odd i when it is even.
        const unsigned gauss_parity = ((N - 1) / 2) & 1 ? 0 : 1;
        const unsigned centre = N / 2;
        for (unsigned k = 0; k < N; ++k) {
            const unsigned i = k < centre ? centre - k : k - centre;
            const Real sign = k < centre ? Real(-1) : Real(1);
            node[k] = i == 0 ? Real(x[0]) : Real(sign * Real(x[i]));
            kronrod[k] = Real(wk[i]);
            gauss[k] = (i & 1) == gauss_parity ? Real(wg[i / 2]) : Real(0);
        }
    }
};

/// The abscissa on [a, b] of a rule's node on [−1, 1], as panel_set evaluates
/// it: a caller that evaluates the integrand there beforehand meets it exactly.
template <class Real>
Real panel_abscissa(const Real& a, const Real& b, const Real& node) {
    return Real((a + b) / 2 + (b - a) / 2 * node);
}

/// Whether an integrand evaluates a panel's nodes at once
/// (`f.values_at(abscissae, values)`, the abscissae ascending), as loops that
/// vectorise, instead of one call per node.
template <class F, class Real, std::size_t N, class = void>
struct evaluates_at_nodes : std::false_type {};
template <class F, class Real, std::size_t N>
struct evaluates_at_nodes<F, Real, N,
                          std::void_t<decltype(std::declval<const F&>().values_at(
                              std::declval<const std::array<Real, N>&>(), std::declval<std::array<Real, N>&>()))>>
    : std::true_type {};

/// One panel's range, Kronrod value and |K − G|. No default member values: a
/// panel set's storage (64 of them) is written before it is read, and zeroing
/// it cost more than an Eq. 15 point's closed form.
template <class Real>
struct panel {
    Real a, b, value, error;
};

/// Panels of one integral, each integrated by the N-point Kronrod rule; up to
/// Capacity of them. `add` integrates a panel, `refine` bisects the panel of
/// largest error until the summed error meets the tolerance or the set is full.
template <class Real, unsigned N = 15, std::size_t Capacity = 64>
class panel_set {
public:
    template <class F>
    void add(F& f, const Real& a, const Real& b) {
        if (!(b > a)) return;
        const panel<Real> p = integrate(f, a, b);
        if (count_ < Capacity) {
            panels_[count_++] = p;
        } else {
            // Full: the panel still counts, it just cannot be refined.
            frozen_value_ += p.value;
            frozen_error_ += p.error;
        }
    }

    /// Bisects until Σ error + extra_error ≤ tolerance · |Σ value + extra_value|
    /// (or full): the extras are parts of the integral computed elsewhere.
    template <class F>
    void refine(F& f, const Real& relative_tolerance, const Real& extra_value = Real(0),
                const Real& extra_error = Real(0)) {
        using std::abs;
        while (count_ < Capacity) {
            Real sum = extra_value + frozen_value_, error = extra_error + frozen_error_;
            std::size_t worst = 0;
            for (std::size_t k = 0; k < count_; ++k) {
                sum += panels_[k].value;
                error += panels_[k].error;
                if (panels_[k].error > panels_[worst].error) worst = k;
            }
            if (count_ == 0 || error <= relative_tolerance * abs(sum)) return;
            const panel<Real> old = panels_[worst];
            const Real mid = (old.a + old.b) / 2;
            if (!(mid > old.a && mid < old.b)) return;  // no room left between representable points
            panels_[worst] = integrate(f, old.a, mid);
            panels_[count_++] = integrate(f, mid, old.b);
        }
    }

    Real value() const {
        compensated_sum<Real> sum(frozen_value_);
        for (std::size_t k = 0; k < count_; ++k) sum.add(panels_[k].value);
        return sum.value();
    }
    Real error() const {
        Real sum = frozen_error_;
        for (std::size_t k = 0; k < count_; ++k) sum += panels_[k].error;
        return sum;
    }
    std::size_t evaluations() const { return evaluations_; }
    std::size_t size() const { return count_; }

private:
    template <class F>
    panel<Real> integrate(F& f, const Real& a, const Real& b) {
        using std::abs;
        const auto& rule = kronrod_rule<Real, N>::get();
        // Copies, which f cannot reach, so that the abscissae's centre and half
        // width are formed once.
        const Real lo = a, hi = b;
        const Real half = (hi - lo) / 2;
        // The Gauss sum only gauges the error: a plain sum serves it.
        compensated_sum<Real> kronrod_sum;
        Real g_sum = 0;
        auto accumulate = [&](unsigned i, const Real& value) {
            kronrod_sum.add(rule.kronrod[i] * value);
            g_sum += rule.gauss[i] * value;
        };
        if constexpr (evaluates_at_nodes<F, Real, N>::value) {
            std::array<Real, N> abscissae, values;
            for (unsigned i = 0; i < N; ++i) abscissae[i] = panel_abscissa(lo, hi, rule.node[i]);
            f.values_at(abscissae, values);
            for (unsigned i = 0; i < N; ++i) accumulate(i, values[i]);
        } else {
            // One pass: storing the values first cost Eq. 7 2 % more instructions.
            for (unsigned i = 0; i < N; ++i) accumulate(i, f(panel_abscissa(lo, hi, rule.node[i])));
        }
        const Real k_sum = kronrod_sum.value();
        evaluations_ += N;
        panel<Real> p;
        p.a = lo;
        p.b = hi;
        p.value = half * k_sum;
        p.error = half * abs(k_sum - g_sum);
        return p;
    }

    std::array<panel<Real>, Capacity> panels_;  // the first count_ are set
    Real frozen_value_ = 0, frozen_error_ = 0;
    std::size_t count_ = 0;
    std::size_t evaluations_ = 0;
};

}  // namespace detail
}  // namespace crushprob

#endif
