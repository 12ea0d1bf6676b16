#ifndef CRUSHPROB_TEST_PCH_HPP
#define CRUSHPROB_TEST_PCH_HPP

// The third-party headers of the test suites, precompiled once and reused by
// every GoogleTest target (tests/CMakeLists.txt, CRUSHPROB_TEST_PCH): parsing
// them took 6.4 s of each test translation unit under g++.
// Only third-party headers belong here, so that crushprob's own headers are
// still parsed in every test and checked for self-containedness by
// crushprob_header_compile, which does not use this file.

#include <Eigen/Dense>
#include <boost/math/constants/constants.hpp>
#include <boost/math/distributions/chi_squared.hpp>
#include <boost/math/distributions/normal.hpp>
#include <boost/math/quadrature/exp_sinh.hpp>
#include <boost/math/quadrature/gauss.hpp>
#include <boost/math/quadrature/gauss_kronrod.hpp>
#include <boost/math/quadrature/tanh_sinh.hpp>
#include <boost/math/special_functions/erf.hpp>
#include <boost/math/special_functions/expm1.hpp>
#include <boost/math/special_functions/gamma.hpp>
#include <boost/math/special_functions/log1p.hpp>
#include <boost/math/tools/roots.hpp>
#include <boost/math/tools/toms748_solve.hpp>
#include <boost/multiprecision/cpp_bin_float.hpp>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#endif
