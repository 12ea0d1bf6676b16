#ifndef CRUSHPROB_CORE_ERROR_HPP
#define CRUSHPROB_CORE_ERROR_HPP

/// \file
/// The exceptions crushprob throws and the parameter checks that raise them.

#include <boost/math/special_functions/fpclassify.hpp>

#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

namespace crushprob {

/// Thrown when a parameter or argument is outside its documented domain.
/// The message names the model, the parameter and the offending value.
class invalid_parameter : public std::invalid_argument {
public:
    using std::invalid_argument::invalid_argument;
};

/// Thrown when a computation cannot reach its result (a quadrature or a root
/// search that does not converge, a result that is not a number).
class computation_error : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

namespace detail {

/// The shortest decimal form that reads back as the same value, so that a
/// message quotes what the user wrote (4.67, not 4.6699999999999999).
template <class Real>
std::string format_value(const Real& value) {
    std::ostringstream out;
    const int max_digits = std::numeric_limits<Real>::max_digits10 > 0 ? std::numeric_limits<Real>::max_digits10 : 40;
    for (int digits = 6; digits <= max_digits; ++digits) {
        out.str("");
        out.precision(digits);
        out << value;
        std::istringstream back(out.str());
        Real parsed{};
        if ((back >> parsed) && parsed == value) break;
    }
    return out.str();
}

[[noreturn]] inline void throw_invalid(const char* model, const char* parameter,
                                        const std::string& requirement, const std::string& value) {
    throw invalid_parameter(std::string("crushprob: ") + model + ": parameter '" + parameter +
                            "' " + requirement + ", got " + value);
}

template <class Real>
void require_finite(const char* model, const char* parameter, const Real& value) {
    if (!(boost::math::isfinite)(value))
        throw_invalid(model, parameter, "must be finite", format_value(value));
}

template <class Real>
void require_positive(const char* model, const char* parameter, const Real& value) {
    if (!(boost::math::isfinite)(value) || !(value > 0))
        throw_invalid(model, parameter, "must be positive and finite", format_value(value));
}

template <class Real>
void require_non_negative(const char* model, const char* parameter, const Real& value) {
    if (!(boost::math::isfinite)(value) || value < 0)
        throw_invalid(model, parameter, "must be non-negative and finite", format_value(value));
}

template <class Real>
void require_not_nan(const char* model, const char* parameter, const Real& value) {
    if ((boost::math::isnan)(value))
        throw_invalid(model, parameter, "must not be NaN", format_value(value));
}

/// Requires finite lower < upper, naming both bounds.
template <class Real>
void require_ordered(const char* model, const char* lower_name, const Real& lower,
                     const char* upper_name, const Real& upper) {
    require_finite(model, lower_name, lower);
    require_finite(model, upper_name, upper);
    if (!(lower < upper))
        throw_invalid(model, upper_name,
                      std::string("must exceed '") + lower_name + "' = " + format_value(lower),
                      format_value(upper));
}

template <class Real>
void require_in_closed_range(const char* model, const char* parameter, const Real& value,
                             const Real& lower, const Real& upper) {
    if (!(value >= lower && value <= upper))
        throw_invalid(model, parameter,
                      "must lie in [" + format_value(lower) + ", " + format_value(upper) + "]",
                      format_value(value));
}

}  // namespace detail
}  // namespace crushprob

#endif
