find_package(GTest REQUIRED)
include(GoogleTest)
find_package(nlohmann_json 3 REQUIRED)

# Every GoogleTest target goes through crushprob_test_target:
#  - it reuses one precompiled header of the third-party headers
#    (support/crushprob_test_pch.hpp): they took about 6 s to parse in each
#    test translation unit;
#  - in Release it is compiled with CRUSHPROB_TEST_OPTIMIZATION instead of
#    -O3: the tests build in half the time and run about 14 % longer (their
#    time is in the 50-digit references, which -Og optimises as well). The examples
#    and benchmarks, and the figure tests that run them, keep -O3; the asan
#    preset builds the same tests at clang -O0, and the ones below at -O1
#    (docs/reliability.md).
option(CRUSHPROB_TEST_PCH "Precompile the tests' third-party headers once" ON)
set(CRUSHPROB_TEST_OPTIMIZATION "-Og" CACHE STRING
    "Optimisation flag of the test executables in Release builds (empty: the build type's own)")
# The tests whose run time is computing (50-digit references, sweeps over
# random scenes), seconds each: they take CRUSHPROB_COMPUTE_HEAVY_OPTIMIZATION
# where it is set (the asan preset: -O1 for them, -O0 for the rest), with a
# precompiled header of their own, since a reused one needs the flags it was
# built with. Under ASan at -O0 each ran 2.5 to 4.7 times longer than at -O1.
set(CRUSHPROB_COMPUTE_HEAVY_TESTS test_fast_paths test_shared_tail_nest test_force_models test_fit_force
    test_bounded_gauss_legendre test_eq7_closed_form test_erfcx test_eq15_closed_form test_io_streaming_memory
    test_narrow_strength)
set(CRUSHPROB_HEAVY_TEST_PCH OFF)
if(CRUSHPROB_TEST_PCH AND CRUSHPROB_COMPUTE_HEAVY_OPTIMIZATION)
  set(CRUSHPROB_HEAVY_TEST_PCH ON)
endif()
# CRUSHPROB_TEST_OPTIMIZATION alone, for the test executables that take no
# precompiled header (the DEM tests, the fuzz replays).
function(crushprob_test_optimization name)
  target_compile_options(${name} PRIVATE $<$<CONFIG:Release>:${CRUSHPROB_TEST_OPTIMIZATION}>)
endfunction()
# The headers' own targets go through the same function.
function(crushprob_test_target name)
  crushprob_test_optimization(${name})
  set(pch crushprob_test_pch)
  if(name IN_LIST CRUSHPROB_COMPUTE_HEAVY_TESTS OR name STREQUAL "crushprob_test_pch_heavy")
    crushprob_compute_heavy(${name})
    if(CRUSHPROB_HEAVY_TEST_PCH)
      set(pch crushprob_test_pch_heavy)
    endif()
  endif()
  if(CRUSHPROB_TEST_PCH AND name STREQUAL pch)
    target_precompile_headers(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/support/crushprob_test_pch.hpp)
  elseif(CRUSHPROB_TEST_PCH)
    target_precompile_headers(${name} REUSE_FROM ${pch})
  endif()
endfunction()
set(pch_targets crushprob_test_pch)
if(CRUSHPROB_HEAVY_TEST_PCH)
  list(APPEND pch_targets crushprob_test_pch_heavy)
endif()
foreach(pch IN LISTS pch_targets)
  add_library(${pch} OBJECT ${CMAKE_CURRENT_SOURCE_DIR}/support/crushprob_test_pch.cpp)
  target_link_libraries(${pch} PRIVATE crushprob::crushprob crushprob_warnings GTest::gtest
                        nlohmann_json::nlohmann_json)
  crushprob_test_target(${pch})
endforeach()

# One GoogleTest executable per tests/unit/*.cpp, so a suite is added by adding a file.
file(GLOB CRUSHPROB_UNIT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*.cpp)
foreach(src IN LISTS CRUSHPROB_UNIT_TESTS)
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE crushprob::crushprob crushprob_warnings GTest::gtest GTest::gtest_main
                        nlohmann_json::nlohmann_json)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
  crushprob_test_target(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)
endforeach()

# Every public header compiles on its own: one translation unit per header.
# The asan preset turns this off: self-containedness does not depend on the
# compiler, the g++ build checks it, and every header reaches clang -Werror
# through the tests that include it; the check cost the sanitizer build about
# 105 s of compile CPU.
option(CRUSHPROB_HEADER_COMPILE_CHECK "Compile each public header in a translation unit of its own" ON)
if(CRUSHPROB_HEADER_COMPILE_CHECK)
  file(GLOB_RECURSE CRUSHPROB_HEADERS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/include/crushprob/*.hpp)
  set(compile_sources "")
  set(needs_json OFF)
  set(needs_gsl OFF)
  foreach(header IN LISTS CRUSHPROB_HEADERS)
    file(RELATIVE_PATH rel ${PROJECT_SOURCE_DIR}/include ${header})
    string(MAKE_C_IDENTIFIER ${rel} id)
    set(tu ${CMAKE_CURRENT_BINARY_DIR}/compile/${id}.cpp)
    file(CONFIGURE OUTPUT ${tu} CONTENT "#include <${rel}>\n#include <${rel}>\nint ${id}_compiles() { return 0; }\n")
    list(APPEND compile_sources ${tu})
    file(READ ${header} text)
    if(text MATCHES "#include <nlohmann/")
      set(needs_json ON)
    endif()
    if(text MATCHES "#include <gsl/")
      set(needs_gsl ON)
    endif()
  endforeach()
  add_library(crushprob_header_compile OBJECT ${compile_sources})
  target_link_libraries(crushprob_header_compile PRIVATE crushprob::crushprob crushprob_warnings)
  if(needs_json)
    find_package(nlohmann_json 3 REQUIRED)
    target_link_libraries(crushprob_header_compile PRIVATE nlohmann_json::nlohmann_json)
  endif()
  if(needs_gsl)
    find_package(GSL REQUIRED)
    target_link_libraries(crushprob_header_compile PRIVATE GSL::gsl)
  endif()
endif()

# The erfcx table of core/erfcx.hpp is what scripts/generate_erfcx_table.cpp writes.
add_executable(generate_erfcx_table ${PROJECT_SOURCE_DIR}/scripts/generate_erfcx_table.cpp)
target_link_libraries(generate_erfcx_table PRIVATE Boost::headers crushprob_warnings)
add_test(NAME erfcx_table_is_generated
  COMMAND ${CMAKE_COMMAND}
    -DGENERATOR=$<TARGET_FILE:generate_erfcx_table>
    -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/erfcx_table.hpp
    -DEXPECTED=${PROJECT_SOURCE_DIR}/include/crushprob/core/detail/erfcx_table.hpp
    -P ${CMAKE_CURRENT_SOURCE_DIR}/support/compare_generated.cmake)

# find_package(crushprob) from an install prefix, as a consumer would.
add_test(NAME consumer_find_package
  COMMAND ${CMAKE_COMMAND}
    -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
    -DBUILD_DIR=${PROJECT_BINARY_DIR}
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer-work
    -DGENERATOR=${CMAKE_GENERATOR}
    -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer_test.cmake)
set_tests_properties(consumer_find_package PROPERTIES TIMEOUT 600)

file(GLOB CRUSHPROB_TEST_SUBDIRS CONFIGURE_DEPENDS LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir IN LISTS CRUSHPROB_TEST_SUBDIRS)
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt AND NOT dir MATCHES "/consumer$")
    add_subdirectory(${dir})
  endif()
endforeach()
