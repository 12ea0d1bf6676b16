# Fuzz targets (issue 7). Each target's corpus and former crashes
# (regressions/) are replayed as a CTest test, fuzz_replay_<target>:
#  - without libFuzzer (g++, clang without CRUSHPROB_FUZZ) by replay_<target>,
#    the target linked with replay_main.cpp;
#  - with CRUSHPROB_FUZZ=ON and clang (the asan preset) by the libFuzzer binary
#    itself, given the files: it runs each once and exits, so the sanitizer
#    build does not compile each target a second time (about 95 s of compile
#    CPU). scripts/reliability.sh then fuzzes each for a bounded time.
option(CRUSHPROB_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
if(CRUSHPROB_FUZZ)
  # Every libFuzzer binary and nothing else: `--target crushprob_fuzz`.
  add_custom_target(crushprob_fuzz)
endif()

set(CRUSHPROB_FUZZ_TARGETS scene_file scene_probability scene_curve readers)
foreach(target IN LISTS CRUSHPROB_FUZZ_TARGETS)
  set(corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${target})
  set(regressions ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${target})
  # The targets that read scene files share the scene corpus.
  if(target STREQUAL "scene_probability" OR target STREQUAL "scene_curve")
    set(corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus/scene_file)
  endif()

  if(CRUSHPROB_FUZZ)
    if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
      message(FATAL_ERROR "CRUSHPROB_FUZZ needs clang (libFuzzer); CMAKE_CXX_COMPILER is ${CMAKE_CXX_COMPILER_ID}")
    endif()
    add_executable(fuzz_${target} fuzz_${target}.cpp)
    target_link_libraries(fuzz_${target} PRIVATE crushprob::crushprob crushprob_warnings nlohmann_json::nlohmann_json)
    target_compile_options(fuzz_${target} PRIVATE -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined
                           -fno-omit-frame-pointer -g)
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer,address,undefined)
    crushprob_compute_heavy(fuzz_${target})
    add_dependencies(crushprob_fuzz fuzz_${target})
    # Files, not directories: given a directory, libFuzzer would start fuzzing.
    file(GLOB inputs CONFIGURE_DEPENDS LIST_DIRECTORIES false ${corpus}/* ${regressions}/*)
    if(NOT inputs)
      message(FATAL_ERROR "fuzz_${target}: no input in ${corpus} or ${regressions}; an empty replay tests nothing")
    endif()
    add_test(NAME fuzz_replay_${target} COMMAND fuzz_${target} ${inputs})
  else()
    add_executable(replay_${target} fuzz_${target}.cpp replay_main.cpp)
    target_link_libraries(replay_${target} PRIVATE crushprob::crushprob crushprob_warnings nlohmann_json::nlohmann_json)
    # A test executable like the others: CRUSHPROB_TEST_OPTIMIZATION, not -O3, in Release.
    crushprob_test_optimization(replay_${target})
    set(inputs ${corpus})
    if(EXISTS ${regressions})
      list(APPEND inputs ${regressions})
    endif()
    add_test(NAME fuzz_replay_${target} COMMAND replay_${target} ${inputs})
  endif()
  set_tests_properties(fuzz_replay_${target} PROPERTIES TIMEOUT 300 LABELS fuzz)
endforeach()
