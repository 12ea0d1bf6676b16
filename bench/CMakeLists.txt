find_package(benchmark REQUIRED)
find_package(GSL REQUIRED)
# GSL serves only the baseline a user would write without crushprob; the
# library headers never include it. callgrind_driver.cpp is compiled by
# callgrind_compare.sh against the headers of any commit; here it is only
# compile-checked, in the trees that check the programs.
crushprob_program(crushprob_bench SOURCES crushprob_bench.cpp LIBRARIES benchmark::benchmark GSL::gsl)
if(CRUSHPROB_SYNTAX_ONLY_PROGRAMS)
  target_sources(crushprob_bench PRIVATE callgrind_driver.cpp)
endif()
# How Eq. 13's Kronrod orders were chosen (docs/performance.md): run by hand,
# given the references file a run of crushprob_bench writes.
crushprob_program(eq13_kronrod_orders SOURCES eq13_kronrod_orders.cpp)
# How many nodes a priori bounded Gauss–Legendre rules would take on Eq. 13's
# panels (docs/performance.md, "The hazards uncapped"): a feasibility estimate.
crushprob_program(eq13_apriori_orders SOURCES eq13_apriori_orders.cpp)
