find_package(GTest REQUIRED)
include(GoogleTest)
find_package(nlohmann_json 3 REQUIRED)

# One GoogleTest executable per tests/unit/*.cpp, so a suite is added by adding a file.
file(GLOB CRUSHPROB_UNIT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*.cpp)
foreach(src IN LISTS CRUSHPROB_UNIT_TESTS)
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE crushprob::crushprob crushprob_warnings GTest::gtest GTest::gtest_main
                        nlohmann_json::nlohmann_json)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)
endforeach()

# Every public header compiles on its own: one translation unit per header.
file(GLOB_RECURSE CRUSHPROB_HEADERS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/include/crushprob/*.hpp)
set(compile_sources "")
set(needs_json OFF)
set(needs_gsl OFF)
foreach(header IN LISTS CRUSHPROB_HEADERS)
  file(RELATIVE_PATH rel ${PROJECT_SOURCE_DIR}/include ${header})
  string(MAKE_C_IDENTIFIER ${rel} id)
  set(tu ${CMAKE_CURRENT_BINARY_DIR}/compile/${id}.cpp)
  file(CONFIGURE OUTPUT ${tu} CONTENT "#include <${rel}>\n#include <${rel}>\nint ${id}_compiles() { return 0; }\n")
  list(APPEND compile_sources ${tu})
  file(READ ${header} text)
  if(text MATCHES "#include <nlohmann/")
    set(needs_json ON)
  endif()
  if(text MATCHES "#include <gsl/")
    set(needs_gsl ON)
  endif()
endforeach()
add_library(crushprob_header_compile OBJECT ${compile_sources})
target_link_libraries(crushprob_header_compile PRIVATE crushprob::crushprob crushprob_warnings)
if(needs_json)
  find_package(nlohmann_json 3 REQUIRED)
  target_link_libraries(crushprob_header_compile PRIVATE nlohmann_json::nlohmann_json)
endif()
if(needs_gsl)
  find_package(GSL REQUIRED)
  target_link_libraries(crushprob_header_compile PRIVATE GSL::gsl)
endif()

# find_package(crushprob) from an install prefix, as a consumer would.
add_test(NAME consumer_find_package
  COMMAND ${CMAKE_COMMAND}
    -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
    -DBUILD_DIR=${PROJECT_BINARY_DIR}
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer-work
    -DGENERATOR=${CMAKE_GENERATOR}
    -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer_test.cmake)
set_tests_properties(consumer_find_package PROPERTIES TIMEOUT 600)

file(GLOB CRUSHPROB_TEST_SUBDIRS CONFIGURE_DEPENDS LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir IN LISTS CRUSHPROB_TEST_SUBDIRS)
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt AND NOT dir MATCHES "/consumer$")
    add_subdirectory(${dir})
  endif()
endforeach()
