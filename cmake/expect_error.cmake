# Runs hevsim with ARGS (comma-separated) and requires exit code 2 (a data error) with EXPECT (a
# regular expression) on stderr: a clear error, not a crash and not a success. Used by the CLI tests.
# ARGS_SEP, when given, is the separator of ARGS instead of the comma (for arguments holding commas).
if(NOT DEFINED ARGS_SEP)
  set(ARGS_SEP ",")
endif()
string(REPLACE "${ARGS_SEP}" ";" args "${ARGS}")
execute_process(COMMAND ${HEVSIM} ${args} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 2)
  message(FATAL_ERROR "expected exit code 2, got ${rc}\nstdout: ${out}\nstderr: ${err}")
endif()
if(NOT err MATCHES "${EXPECT}")
  message(FATAL_ERROR "stderr does not match \"${EXPECT}\": ${err}")
endif()
