# Runs hevsim with ARGS (comma-separated) and requires exit code 2 (a data error) with EXPECT (a
# regular expression) on stderr: a clear error, not a crash and not a success. Used by the CLI tests.
# ARGS_SEP, when given, is the separator of ARGS instead of the comma (for arguments holding commas).
if(NOT DEFINED ARGS_SEP)
  set(ARGS_SEP ",")
endif()
string(REPLACE "${ARGS_SEP}" ";" args "${ARGS}")
execute_process(COMMAND ${HEVSIM} ${args} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
include(${CMAKE_CURRENT_LIST_DIR}/check_data_error.cmake)
hevsim_check_data_error("" "${rc}" "${out}" "${err}" "${EXPECT}")
