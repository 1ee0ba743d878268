# hevsim_check_data_error(WHAT RC OUT ERR EXPECT): a command refused its input as a data error:
# exit code 2 and EXPECT (a regular expression) on stderr; else a failure naming WHAT.
function(hevsim_check_data_error what rc out err expect)
  if(NOT rc EQUAL 2)
    message(FATAL_ERROR "${what}expected exit code 2, got ${rc}\nstdout: ${out}\nstderr: ${err}")
  endif()
  if(NOT err MATCHES "${expect}")
    message(FATAL_ERROR "${what}stderr does not match \"${expect}\": ${err}")
  endif()
endfunction()
