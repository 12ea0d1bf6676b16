# DEM kernel tests (issue 3): small samples so the whole suite stays well
# under two minutes in Release on two cores.
include(${PROJECT_SOURCE_DIR}/examples/dem/kernel.cmake)
add_executable(dem_tests
  test_contact_law.cpp
  test_collisions.cpp
  test_system.cpp
  test_validation.cpp
  test_statistics.cpp
  test_strength.cpp
  test_crush_probability.cpp)
target_link_libraries(dem_tests PRIVATE crushprob_dem_kernel crushprob_warnings GTest::gtest GTest::gtest_main)
# The tests' own code is light (the kernel library they call keeps its -O3):
# CRUSHPROB_TEST_OPTIMIZATION in Release, as the other test executables.
crushprob_test_optimization(dem_tests)
crushprob_compute_heavy(dem_tests)
gtest_discover_tests(dem_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300 LABELS dem)

# The driver end to end (needs the examples, which define crushprob-dem).
if(CRUSHPROB_BUILD_EXAMPLES)
  add_executable(dem_driver_tests test_driver.cpp)
  target_link_libraries(dem_driver_tests PRIVATE crushprob_warnings GTest::gtest GTest::gtest_main)
  target_compile_features(dem_driver_tests PRIVATE cxx_std_17)
  crushprob_test_optimization(dem_driver_tests)
  target_compile_definitions(dem_driver_tests PRIVATE CRUSHPROB_DEM_DRIVER="$<TARGET_FILE:crushprob-dem>")
  add_dependencies(dem_driver_tests crushprob-dem)
  gtest_discover_tests(dem_driver_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300 LABELS dem)
endif()
