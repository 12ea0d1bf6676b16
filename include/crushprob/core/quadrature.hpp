#ifndef CRUSHPROB_CORE_QUADRATURE_HPP
#define CRUSHPROB_CORE_QUADRATURE_HPP

/// \file
/// Adapters over Boost.Math's quadratures that return their diagnostics (value,
/// error estimate, L1 norm, number of integrand evaluations) in one value.

#include <crushprob/core/error.hpp>

#include <boost/math/quadrature/exp_sinh.hpp>
#include <boost/math/quadrature/tanh_sinh.hpp>
#include <boost/math/tools/precision.hpp>

#include <cstddef>

namespace crushprob {

/// What a quadrature returns.
template <class Real>
struct quadrature_result {
    /// The integral's estimate.
    Real value = 0;
    /// Estimate of the absolute error of value.
    Real abs_error = 0;
    /// ∫|f|, the scale against which a relative tolerance is judged.
    Real l1 = 0;
    /// Number of integrand evaluations the quadrature cost.
    std::size_t evaluations = 0;
};

namespace detail {

/// One tanh–sinh integrator per real type and thread: building its node tables
/// is the expensive part, and it extends them lazily, so threads do not share one.
/// (Non-const: Boost 1.74's const integrate overloads do not resolve under g++ 12.)
template <class Real>
boost::math::quadrature::tanh_sinh<Real>& shared_tanh_sinh() {
    thread_local boost::math::quadrature::tanh_sinh<Real> integrator(15);
    return integrator;
}

template <class Real>
boost::math::quadrature::exp_sinh<Real>& shared_exp_sinh() {
    thread_local boost::math::quadrature::exp_sinh<Real> integrator(12);
    return integrator;
}

template <class Real>
void require_tolerance(const Real& relative_tolerance) {
    // Below a few ulps the error estimates are rounding noise and refinement cannot stop.
    const Real floor = 4 * boost::math::tools::epsilon<Real>();
    if (!(relative_tolerance >= floor && relative_tolerance < 1))
        throw_invalid("quadrature", "relative_tolerance",
                      "must lie in [4 epsilon, 1) = [" + format_value(floor) + ", 1)",
                      format_value(relative_tolerance));
}

}  // namespace detail

/// ∫_a^b f by tanh–sinh, robust to endpoint singularities and boundary layers.
template <class Real, class F>
quadrature_result<Real> integrate_tanh_sinh(F&& f, const Real& a, const Real& b, const Real& relative_tolerance) {
    detail::require_tolerance(relative_tolerance);
    quadrature_result<Real> result;
    std::size_t count = 0;
    std::size_t levels = 0;
    auto counted = [&](const Real& x) {
        ++count;
        return f(x);
    };
    result.value = detail::shared_tanh_sinh<Real>().integrate(counted, a, b, relative_tolerance,
                                                              &result.abs_error, &result.l1, &levels);
    result.evaluations = count;
    return result;
}

/// ∫_a^∞ f by exp–sinh.
template <class Real, class F>
quadrature_result<Real> integrate_exp_sinh(F&& f, const Real& a, const Real& relative_tolerance) {
    detail::require_tolerance(relative_tolerance);
    quadrature_result<Real> result;
    std::size_t count = 0;
    std::size_t levels = 0;
    auto counted = [&](const Real& x) {
        ++count;
        return f(x);
    };
    result.value = detail::shared_exp_sinh<Real>().integrate(
        counted, a, boost::math::tools::max_value<Real>(), relative_tolerance, &result.abs_error, &result.l1, &levels);
    result.evaluations = count;
    return result;
}

}  // namespace crushprob

#endif
