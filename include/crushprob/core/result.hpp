#ifndef CRUSHPROB_CORE_RESULT_HPP
#define CRUSHPROB_CORE_RESULT_HPP

/// \file
/// What an evaluation of P(F̄) returns, and the options that control it.

#include <cstddef>

namespace crushprob {

/// Controls the work done by a probability evaluation.
template <class Real>
struct evaluation_options {
    /// Requested relative accuracy of P (and so absolute accuracy of ln P).
    Real relative_tolerance = Real(1e-12);
    /// Bisection depth of the adaptive quadratures (each level halves a panel).
    unsigned max_depth = 30;
};

/// The probability of one crush at one mean maximum force F̄, with diagnostics.
template <class Real>
struct probability_result {
    /// P(F̄); underflows to 0 where ln P < ln(smallest Real).
    Real value = 0;
    /// ln P, exact where value underflows.
    Real log_value = 0;
    /// Estimated absolute error of value (relative error times value).
    Real abs_error = 0;
    /// Estimated relative error of value, equal to the absolute error of log_value.
    Real rel_error = 0;
    /// Number of evaluations of model functions (pdf, survival) the result cost.
    std::size_t evaluations = 0;
    /// False when any model was evaluated outside its domain of validity
    /// (e.g. the exponential tail below its f_min) or when P exceeds one.
    bool valid = true;
    /// True when every model was evaluated inside its domain of validity.
    bool within_domain = true;
};

}  // namespace crushprob

#endif
