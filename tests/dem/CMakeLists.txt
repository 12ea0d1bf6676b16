# DEM kernel tests (issue 3): small samples so the whole suite stays well
# under two minutes in Release on two cores.
include(${PROJECT_SOURCE_DIR}/examples/dem/kernel.cmake)
add_executable(dem_tests
  test_contact_law.cpp
  test_collisions.cpp
  test_system.cpp
  test_validation.cpp
  test_statistics.cpp
  test_strength.cpp)
target_link_libraries(dem_tests PRIVATE crushprob_dem_kernel crushprob_warnings GTest::gtest GTest::gtest_main)
gtest_discover_tests(dem_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300 LABELS dem)
