# Fuzz targets (issue 7). Each target is built two ways:
#  - always, linked with replay_main.cpp, as a CTest test that replays the seed
#    corpus and every former crash (regressions/) - with g++, clang and the
#    sanitizer preset alike;
#  - with CRUSHPROB_FUZZ=ON and clang, as a libFuzzer binary (the asan preset;
#    scripts/reliability.sh runs each for a bounded time).
option(CRUSHPROB_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
if(CRUSHPROB_FUZZ)
  # Every libFuzzer binary and nothing else: `--target crushprob_fuzz`.
  add_custom_target(crushprob_fuzz)
endif()

set(CRUSHPROB_FUZZ_TARGETS scene_file scene_probability readers)
foreach(target IN LISTS CRUSHPROB_FUZZ_TARGETS)
  set(corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${target})
  set(regressions ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${target})
  # Both targets read scene files: they share the scene corpus.
  if(target STREQUAL "scene_probability")
    set(corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus/scene_file)
  endif()

  add_executable(replay_${target} fuzz_${target}.cpp replay_main.cpp)
  target_link_libraries(replay_${target} PRIVATE crushprob::crushprob crushprob_warnings nlohmann_json::nlohmann_json)
  set(inputs ${corpus})
  if(EXISTS ${regressions})
    list(APPEND inputs ${regressions})
  endif()
  add_test(NAME fuzz_replay_${target} COMMAND replay_${target} ${inputs})
  set_tests_properties(fuzz_replay_${target} PROPERTIES TIMEOUT 300 LABELS fuzz)

  if(CRUSHPROB_FUZZ)
    if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
      message(FATAL_ERROR "CRUSHPROB_FUZZ needs clang (libFuzzer); CMAKE_CXX_COMPILER is ${CMAKE_CXX_COMPILER_ID}")
    endif()
    add_executable(fuzz_${target} fuzz_${target}.cpp)
    target_link_libraries(fuzz_${target} PRIVATE crushprob::crushprob crushprob_warnings nlohmann_json::nlohmann_json)
    target_compile_options(fuzz_${target} PRIVATE -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined
                           -fno-omit-frame-pointer -g)
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer,address,undefined)
    add_dependencies(crushprob_fuzz fuzz_${target})
  endif()
endforeach()
