# The bundled DEM kernel (issue 3): a static library the driver and the tests share.
find_package(OpenMP)
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

add_library(crushprob_dem_kernel STATIC
  src/simulation.cpp
  src/preparation.cpp
  src/output.cpp
  src/strength_draw.cpp)
target_include_directories(crushprob_dem_kernel PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(crushprob_dem_kernel PUBLIC cxx_std_17)
target_link_libraries(crushprob_dem_kernel PUBLIC crushprob::crushprob PRIVATE crushprob_warnings nlohmann_json::nlohmann_json)
if(OpenMP_CXX_FOUND)
  target_link_libraries(crushprob_dem_kernel PUBLIC OpenMP::OpenMP_CXX)
endif()
# The force loop is the hot path: let the compiler use the host's vector units
# only when asked, so binaries stay portable by default.
option(CRUSHPROB_DEM_NATIVE "Compile the DEM kernel with -march=native" OFF)
if(CRUSHPROB_DEM_NATIVE)
  target_compile_options(crushprob_dem_kernel PRIVATE -march=native)
endif()

add_executable(crushprob-dem src/driver.cpp)
target_link_libraries(crushprob-dem PRIVATE crushprob_dem_kernel crushprob_warnings CLI11::CLI11)
