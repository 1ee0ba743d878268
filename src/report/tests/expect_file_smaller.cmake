# Requires that a file is smaller than a number of bytes. -DFILE=path -DMAX_BYTES=n
if(NOT EXISTS "${FILE}")
  message(FATAL_ERROR "${FILE}: not found")
endif()
file(SIZE "${FILE}" size)
if(NOT size LESS MAX_BYTES)
  message(FATAL_ERROR "${FILE}: ${size} bytes, expected fewer than ${MAX_BYTES}")
endif()
message(STATUS "${FILE}: ${size} bytes (< ${MAX_BYTES})")
