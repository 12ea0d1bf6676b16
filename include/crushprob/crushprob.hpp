#ifndef CRUSHPROB_CRUSHPROB_HPP
#define CRUSHPROB_CRUSHPROB_HPP

/// \file
/// Umbrella header: every core model, the composition into P(F̄), and the
/// paper's models with their printed constants (crushprob/paper.hpp).
/// Optional headers (GSL-backed fits, JSON scene files, data readers) are not included.

#include <crushprob/core/error.hpp>
#include <crushprob/core/quadrature.hpp>
#include <crushprob/core/result.hpp>
#include <crushprob/core/special_functions.hpp>
#include <crushprob/force/callable.hpp>
#include <crushprob/force/exponential_tail.hpp>
#include <crushprob/force/power_exponential.hpp>
#include <crushprob/force/tabulated.hpp>
#include <crushprob/force/two_regime.hpp>
#include <crushprob/interpolated_curve.hpp>
#include <crushprob/paper.hpp>
#include <crushprob/probability.hpp>
#include <crushprob/size/sieve_table.hpp>
#include <crushprob/size/truncated_lognormal.hpp>
#include <crushprob/size/uniform_radius.hpp>
#include <crushprob/strength/callable.hpp>
#include <crushprob/strength/characteristic_stress.hpp>
#include <crushprob/strength/lognormal.hpp>
#include <crushprob/strength/power_law.hpp>
#include <crushprob/strength/uniform.hpp>
#include <crushprob/strength/weibull.hpp>
#include <crushprob/strength/weibull_characteristic_stress.hpp>

#endif
