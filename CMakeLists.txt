cmake_minimum_required(VERSION 3.25)
project(crushprob VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Probability of grain crushing from force, strength and size statistics")

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# Plain C++17: with GNU extensions Boost.Math routes constants through __float128,
# which would need libquadmath in every consumer.
set(CMAKE_CXX_EXTENSIONS OFF)

option(CRUSHPROB_BUILD_TESTS "Build the test suites" ${PROJECT_IS_TOP_LEVEL})
option(CRUSHPROB_BUILD_EXAMPLES "Build the example programs (CLI, DEM kernel, figures)" ${PROJECT_IS_TOP_LEVEL})
option(CRUSHPROB_BUILD_BENCHMARKS "Build the Google Benchmark programs" ${PROJECT_IS_TOP_LEVEL})
option(CRUSHPROB_SYNTAX_ONLY_PROGRAMS "Only compile-check (-fsyntax-only) the benchmarks and the figure programs, as the asan preset does" OFF)
option(CRUSHPROB_WERROR "Treat warnings as errors in the project's own targets" OFF)

# Debian's Boost 1.74 ships Boost::headers (Boost.Math is header-only).
find_package(Boost 1.74 REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)

add_library(crushprob INTERFACE)
add_library(crushprob::crushprob ALIAS crushprob)
target_include_directories(crushprob INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(crushprob INTERFACE Boost::headers Eigen3::Eigen)
target_compile_features(crushprob INTERFACE cxx_std_17)

# Warning flags for the project's own executables, never forced on consumers.
add_library(crushprob_warnings INTERFACE)
target_compile_options(crushprob_warnings INTERFACE -Wall -Wextra -Wpedantic
  $<$<BOOL:${CRUSHPROB_WERROR}>:-Werror>)

# The asan preset compiles at -O0: its compile time is two thirds of -O1's,
# and most of its tests take well under a second either way. The targets
# whose tests spend seconds computing take this flag after the build type's
# own: the DEM kernel and the programs and tests that run it (its tests ran
# 13 times longer at -O0), the unit tests of the 50-digit sweeps, and the
# libFuzzer targets, whose executions per second are their coverage
# (docs/reliability.md has the measurements). Empty: one flag for all.
set(CRUSHPROB_COMPUTE_HEAVY_OPTIMIZATION "" CACHE STRING
    "Optimisation flag of the targets whose tests spend their time computing (empty: the build type's own)")
function(crushprob_compute_heavy)
  if(CRUSHPROB_COMPUTE_HEAVY_OPTIMIZATION)
    foreach(target IN LISTS ARGN)
      target_compile_options(${target} PRIVATE ${CRUSHPROB_COMPUTE_HEAVY_OPTIMIZATION})
    endforeach()
  endif()
endfunction()

# A program no test runs under the sanitizers (the benchmarks, the figure
# programs: the release stage runs them at -O3, and their parts, the DEM kernel,
# the fits and the readers, have sanitized tests of their own) is, in the asan
# tree, only compile-checked: clang emits all its warnings from the front end,
# and -fsyntax-only stops there (crushprob_bench.cpp: 13 s instead of the 134 s
# of an ASan -O1 compile). No object file is written, so ninja reruns the check
# on every build of that tree.
function(crushprob_program name)
  cmake_parse_arguments(PARSE_ARGV 1 program "" "" "SOURCES;LIBRARIES")
  if(CRUSHPROB_SYNTAX_ONLY_PROGRAMS)
    add_library(${name} OBJECT ${program_SOURCES})
    target_compile_options(${name} PRIVATE -fsyntax-only)
  else()
    add_executable(${name} ${program_SOURCES})
  endif()
  target_link_libraries(${name} PRIVATE crushprob::crushprob crushprob_warnings ${program_LIBRARIES})
endfunction()

install(TARGETS crushprob EXPORT crushprobTargets)
install(DIRECTORY include/crushprob DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
set(CRUSHPROB_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/crushprob)
install(EXPORT crushprobTargets NAMESPACE crushprob:: DESTINATION ${CRUSHPROB_CMAKE_DIR})
configure_package_config_file(cmake/crushprobConfig.cmake.in
  ${PROJECT_BINARY_DIR}/crushprobConfig.cmake INSTALL_DESTINATION ${CRUSHPROB_CMAKE_DIR})
# Header-only: any architecture may consume it.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/crushprobConfigVersion.cmake
  COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
install(FILES ${PROJECT_BINARY_DIR}/crushprobConfig.cmake
              ${PROJECT_BINARY_DIR}/crushprobConfigVersion.cmake
        DESTINATION ${CRUSHPROB_CMAKE_DIR})

if(CRUSHPROB_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(CRUSHPROB_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(CRUSHPROB_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

# Doxygen API reference: `cmake --build --preset release --target docs`.
# The CTest test docs_warning_free runs the same Doxyfile and fails on every
# warning not listed in cmake/doxygen-known-warnings.txt (the headers not yet
# documented; the list only shrinks), so a new undocumented public type or
# function fails the tests.
find_package(Doxygen QUIET)
if(DOXYGEN_FOUND)
  set(DOXYGEN_PROJECT_NAME crushprob)
  set(DOXYGEN_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/docs)
  set(DOXYGEN_EXTRACT_ALL NO)
  set(DOXYGEN_WARN_IF_UNDOCUMENTED YES)
  set(DOXYGEN_EXCLUDE_PATTERNS */detail/*)
  set(DOXYGEN_EXCLUDE_SYMBOLS detail)
  set(DOXYGEN_USE_MDFILE_AS_MAINPAGE ${PROJECT_SOURCE_DIR}/README.md)
  doxygen_add_docs(docs ${PROJECT_SOURCE_DIR}/include/crushprob ${PROJECT_SOURCE_DIR}/README.md
                   COMMENT "Doxygen API reference into ${PROJECT_BINARY_DIR}/docs")
  if(CRUSHPROB_BUILD_TESTS)
    add_test(NAME docs_warning_free
             COMMAND bash ${PROJECT_SOURCE_DIR}/cmake/check_doxygen_warnings.sh ${DOXYGEN_EXECUTABLE}
                     ${PROJECT_BINARY_DIR}/Doxyfile.docs ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/docs-check
             WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_tests_properties(docs_warning_free PROPERTIES TIMEOUT 300 LABELS docs)
  endif()
elseif(CRUSHPROB_BUILD_TESTS)
  message(STATUS "doxygen not found: no docs target, no docs_warning_free test "
                 "(scripts/install-deps.sh installs it)")
endif()
