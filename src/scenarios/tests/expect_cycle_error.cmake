# Runs `hevsim cycle VEHICLE CYCLE` and requires exit code 2 (data error) with EXPECT on stderr.
execute_process(COMMAND ${HEVSIM} cycle ${VEHICLE} ${CYCLE} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 2)
  message(FATAL_ERROR "expected exit code 2, got ${rc}\nstdout: ${out}\nstderr: ${err}")
endif()
if(NOT err MATCHES "${EXPECT}")
  message(FATAL_ERROR "stderr does not match \"${EXPECT}\": ${err}")
endif()
