# Runs GENERATOR and fails unless what it writes is the committed file EXPECTED
# (a generated table that drifted from its generator). OUTPUT: where to write.
execute_process(COMMAND ${GENERATOR} OUTPUT_FILE ${OUTPUT} RESULT_VARIABLE status)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "${GENERATOR} failed: ${status}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${OUTPUT} ${EXPECTED} RESULT_VARIABLE differs)
if(differs)
  message(FATAL_ERROR "${EXPECTED} is not what ${GENERATOR} writes (${OUTPUT}): regenerate it")
endif()
