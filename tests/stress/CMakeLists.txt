# Stress suites (issue 7). Each binary is one CTest test, not one per TEST: the
# property tests reuse the 50-digit references the sweeps computed, which only
# works within one process.
#
# The sweeps (hundreds of 50-digit references, ~1 min in Release) are left out
# of the sanitizer build, where they would take many times that.
option(CRUSHPROB_STRESS_SWEEPS "Build the parameter sweeps of tests/stress" ON)

file(GLOB CRUSHPROB_STRESS_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(src IN LISTS CRUSHPROB_STRESS_TESTS)
  get_filename_component(name ${src} NAME_WE)
  if(name STREQUAL "test_stress_sweeps" AND NOT CRUSHPROB_STRESS_SWEEPS)
    continue()
  endif()
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE crushprob::crushprob crushprob_warnings GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
  crushprob_test_target(${name})
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES TIMEOUT 900 LABELS stress)
endforeach()
