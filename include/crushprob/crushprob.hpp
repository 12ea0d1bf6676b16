#ifndef CRUSHPROB_CRUSHPROB_HPP
#define CRUSHPROB_CRUSHPROB_HPP

/// \file
/// Umbrella header: every core model and the composition into P(F̄).
/// Optional headers (GSL-backed, JSON scene files) are not included here.

#include <crushprob/core/error.hpp>
#include <crushprob/core/result.hpp>

#endif
