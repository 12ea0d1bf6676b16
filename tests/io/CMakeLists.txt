# The readers of contact data (include/crushprob/io/): unit tests on committed
# fixtures, malformed-input tests, the streaming memory test and a streaming
# benchmark.
set(io_tests test_io_csv test_io_dumps test_io_reduce test_io_malformed test_io_streaming_memory)
foreach(name IN LISTS io_tests)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE crushprob::crushprob crushprob_warnings GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE CRUSHPROB_IO_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
  crushprob_test_target(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endforeach()
find_package(Threads REQUIRED)
target_link_libraries(test_io_streaming_memory PRIVATE Threads::Threads)

if(CRUSHPROB_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(bench_io_streaming bench_io_streaming.cpp)
  target_link_libraries(bench_io_streaming PRIVATE crushprob::crushprob crushprob_warnings benchmark::benchmark)
endif()

# The LAMMPS deck of examples/lammps/, run and read back. One process runs the
# deck once, so the test is registered as a whole; it reports SKIPPED (with
# the reason) when no lmp was found.
find_program(CRUSHPROB_LMP lmp)
add_executable(test_lammps_deck test_lammps_deck.cpp)
target_link_libraries(test_lammps_deck PRIVATE crushprob::crushprob crushprob_warnings GTest::gtest_main)
crushprob_test_target(test_lammps_deck)
target_compile_definitions(test_lammps_deck PRIVATE
  CRUSHPROB_LMP_EXECUTABLE="${CRUSHPROB_LMP}"
  CRUSHPROB_LAMMPS_DECK="${PROJECT_SOURCE_DIR}/examples/lammps/in.compress"
  CRUSHPROB_DECK_WORK_DIR="${CMAKE_CURRENT_BINARY_DIR}/lammps_deck")
add_test(NAME lammps_deck COMMAND test_lammps_deck)
set_tests_properties(lammps_deck PROPERTIES TIMEOUT 600 SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")
