# The DEM kernel library, shared by the driver (examples/dem) and the tests
# (tests/dem). The top-level project adds tests/ before examples/, so whichever
# comes first defines the target; both find the packages its interface names.
find_package(OpenMP)
find_package(nlohmann_json 3 REQUIRED)
if(NOT TARGET crushprob_dem_kernel)
  set(_dem_dir ${CMAKE_CURRENT_LIST_DIR})
  add_library(crushprob_dem_kernel STATIC
    ${_dem_dir}/src/simulation.cpp
    ${_dem_dir}/src/preparation.cpp
    ${_dem_dir}/src/output.cpp
    ${_dem_dir}/src/strength_draw.cpp)
  target_include_directories(crushprob_dem_kernel PUBLIC ${_dem_dir}/include)
  target_compile_features(crushprob_dem_kernel PUBLIC cxx_std_17)
  target_link_libraries(crushprob_dem_kernel PUBLIC crushprob::crushprob
                        PRIVATE crushprob_warnings nlohmann_json::nlohmann_json)
  if(OpenMP_CXX_FOUND)
    target_link_libraries(crushprob_dem_kernel PUBLIC OpenMP::OpenMP_CXX)
  endif()
  # sqrt inline without the errno branch (the kernel never reads errno; the
  # results are the same bits): -2 % instructions per step (docs/dem.md).
  target_compile_options(crushprob_dem_kernel PRIVATE -fno-math-errno)
  crushprob_compute_heavy(crushprob_dem_kernel)
  # Never fuse a * b + c into one rounding (GCC's default in GNU mode
  # wherever FMA is available, e.g. with CRUSHPROB_DEM_NATIVE): the portable,
  # AVX2 and AVX-512 loops must give the same bits (docs/dem.md).
  target_compile_options(crushprob_dem_kernel PRIVATE -ffp-contract=off)
  # The hot loops pick AVX2 or AVX-512 at run time (simulation.cpp) without
  # this; the option only lets the compiler tune the rest of the kernel for
  # the host. Off by default, so binaries stay portable.
  option(CRUSHPROB_DEM_NATIVE "Compile the DEM kernel with -march=native" OFF)
  if(CRUSHPROB_DEM_NATIVE)
    target_compile_options(crushprob_dem_kernel PRIVATE -march=native)
  endif()
endif()
