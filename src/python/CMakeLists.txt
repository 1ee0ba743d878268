# The Python package hevsim in the build tree: build/python/hevsim/ holds the package's files
# (copied from python/hevsim/ at every build) and the extension hevsim/_core*.so, so that
# PYTHONPATH=build/python imports it. See cmake/python.cmake for the interpreter and packages.
# The libraries the extension links are compiled as position-independent code (a shared object
# holds them). Without semantic interposition GCC inlines and calls their functions as in the
# executable's -fPIE code, so the command-line tool does not pay for the module. Only these
# targets: the executables and tests keep their flags (and their ccache entries).
foreach(lib hevsim_numerics hevsim_io hevsim_transmission hevsim_hybrid_control hevsim_conventional_calibration hevsim_driver hevsim_components
            hevsim_cycle hevsim_vehicle hevsim_sim hevsim_hybrid hevsim_conventional hevsim_scenarios)
  set_target_properties(${lib} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_compile_options(${lib} PRIVATE -fno-semantic-interposition)
endforeach()

set(HEVSIM_PYTHON_DIR ${PROJECT_BINARY_DIR}/python CACHE INTERNAL "")
# NO_EXTRAS: no link-time optimisation of the module (pybind11 default; a serial LTO link at every
# build, for a binding that only calls into the libraries).
pybind11_add_module(hevsim_python MODULE NO_EXTRAS module.cpp)
set_target_properties(hevsim_python PROPERTIES OUTPUT_NAME _core LIBRARY_OUTPUT_DIRECTORY ${HEVSIM_PYTHON_DIR}/hevsim)
target_link_libraries(hevsim_python PRIVATE hevsim_scenarios hevsim_sim hevsim_vehicle hevsim_transmission hevsim_io
  nlohmann_json::nlohmann_json fmt::fmt-header-only hevsim_warnings)

file(GLOB HEVSIM_PYTHON_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/python/hevsim/*.py ${PROJECT_SOURCE_DIR}/python/hevsim/*.pyi
     ${PROJECT_SOURCE_DIR}/python/hevsim/py.typed)
set(copied)
foreach(f ${HEVSIM_PYTHON_SOURCES})
  get_filename_component(name ${f} NAME)
  add_custom_command(OUTPUT ${HEVSIM_PYTHON_DIR}/hevsim/${name} DEPENDS ${f}
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${f} ${HEVSIM_PYTHON_DIR}/hevsim/${name} VERBATIM)
  list(APPEND copied ${HEVSIM_PYTHON_DIR}/hevsim/${name})
endforeach()
add_custom_target(hevsim_python_package ALL DEPENDS ${copied})
add_dependencies(hevsim_python hevsim_python_package)

if(HEVSIM_BUILD_TESTS)
  # One ctest per pytest file (python/tests/test_*.py), run with the module's interpreter on the
  # built package and the built executable (the tests compare the module with the CLI).
  file(GLOB HEVSIM_PYTEST_FILES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/python/tests/test_*.py)
  foreach(f ${HEVSIM_PYTEST_FILES})
    get_filename_component(name ${f} NAME_WE)
    add_test(NAME python_${name}
      COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${f}
      WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    # The sweep tests run two worker processes and the thread tests two threads: they count as
    # two processors, so that `ctest -j2` runs nothing beside them (a browser test starved of
    # the CPU beside a Dask cluster ran past its 120 s render wait on a busy machine).
    set(processors 1)
    if(name MATCHES "dask|threads")
      set(processors 2)
    endif()
    set_tests_properties(python_${name} PROPERTIES TIMEOUT 300 LABELS python PROCESSORS ${processors}
      ENVIRONMENT "PYTHONPATH=${HEVSIM_PYTHON_DIR};HEVSIM_EXECUTABLE=$<TARGET_FILE:hevsim>;PYTHONDONTWRITEBYTECODE=1")
  endforeach()
endif()
