# The paper's figures, end to end: DEM kernel runs, fits, predictions, CSV and PNG.
find_package(CLI11 CONFIG REQUIRED)
foreach(figure fig6 fig9)
  crushprob_program(${figure} SOURCES ${figure}.cpp LIBRARIES CLI11::CLI11)
  add_dependencies(${figure} crushprob-dem)
endforeach()

# The pipeline end to end at a small size: DEM runs, fits, predictions, files.
if(CRUSHPROB_BUILD_TESTS AND NOT CRUSHPROB_SYNTAX_ONLY_PROGRAMS)
  add_test(NAME figures_pipeline_small
    COMMAND ${CMAKE_COMMAND} -DFIG6=$<TARGET_FILE:fig6> -DFIG9=$<TARGET_FILE:fig9>
            -DOUT=${CMAKE_CURRENT_BINARY_DIR}/pipeline-small -P ${CMAKE_CURRENT_SOURCE_DIR}/run_pipeline_test.cmake)
  set_tests_properties(figures_pipeline_small PROPERTIES TIMEOUT 900 LABELS figures)
endif()
