find_package(benchmark REQUIRED)
find_package(GSL REQUIRED)
# GSL serves only the baseline a user would write without crushprob; the
# library headers never include it.
add_executable(crushprob_bench crushprob_bench.cpp)
target_link_libraries(crushprob_bench PRIVATE crushprob::crushprob crushprob_warnings benchmark::benchmark GSL::gsl)
