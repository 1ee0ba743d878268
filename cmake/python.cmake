# The Python module `hevsim` (src/python/, python/hevsim/): pybind11 and NumPy from Debian.
#
# Debian's python3-pybind11, python3-numpy, python3-distributed, python3-pytest and
# python3-pandas install for Debian's own interpreter, /usr/bin/python3; a python3 found first
# on PATH (pyenv, a virtualenv) may lack them. So /usr/bin/python3 is the interpreter when it
# exists and none is named (-DPython_EXECUTABLE=... names another), and the build fails at
# configure time, naming the missing package, rather than later at import.
#
# Not built under the sanitizers or for fuzzing: an extension built with ASan cannot be loaded
# into an interpreter that was not (ASan must be the first library of the process), and the
# fuzz build uses clang with libFuzzer. HEVSIM_PYTHON=OFF skips it anywhere.
option(HEVSIM_PYTHON "Build the Python module hevsim (pybind11, NumPy) and its pytest tests" ON)
if(HEVSIM_PYTHON AND (HEVSIM_SANITIZE OR HEVSIM_FUZZ))
  message(STATUS "hevsim: the Python module is not built with HEVSIM_SANITIZE or HEVSIM_FUZZ "
                 "(an ASan-built extension cannot be loaded into a python built without ASan)")
  set(HEVSIM_PYTHON OFF)  # a normal variable: the cache keeps what was asked for
endif()

if(HEVSIM_PYTHON)
  if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 2.6 CONFIG)
  if(NOT pybind11_FOUND)
    message(FATAL_ERROR "hevsim: pybind11 not found for ${Python_EXECUTABLE} (Debian: apt-get install pybind11-dev "
                        "python3-pybind11; scripts/setup.sh does), or configure with -DHEVSIM_PYTHON=OFF")
  endif()
  # The module needs NumPy at run time (its arrays), the tests pytest and dask.distributed.
  foreach(mod numpy pytest distributed)
    execute_process(COMMAND ${Python_EXECUTABLE} -c "import ${mod}" RESULT_VARIABLE missing OUTPUT_QUIET ERROR_QUIET)
    if(missing)
      message(FATAL_ERROR "hevsim: ${Python_EXECUTABLE} cannot import ${mod} (Debian: python3-numpy, python3-pytest, "
                          "python3-distributed; scripts/setup.sh installs them), or configure with -DHEVSIM_PYTHON=OFF")
    endif()
  endforeach()
endif()
