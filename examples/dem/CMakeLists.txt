# The bundled DEM kernel (issue 3) and its driver crushprob-dem.
include(${CMAKE_CURRENT_SOURCE_DIR}/kernel.cmake)
find_package(CLI11 CONFIG REQUIRED)
add_executable(crushprob-dem src/driver.cpp)
target_link_libraries(crushprob-dem PRIVATE crushprob_dem_kernel crushprob_warnings CLI11::CLI11)
crushprob_compute_heavy(crushprob-dem)
