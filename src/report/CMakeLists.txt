# Reports people can look at: one self-contained HTML file with Plotly.js inlined, and
# MATLAB .mat exports (libmatio) so that a Simulink user can overlay results.
find_package(PkgConfig REQUIRED)
pkg_check_modules(MATIO REQUIRED IMPORTED_TARGET matio)
# libmatio pulls in HDF5, curl, TLS, Kerberos and LDAP: hevsim loads it (dlopen) only when a .mat
# file is written, so it is not linked; its header gives the functions' types.
set(HEVSIM_MATIO_LIBRARY "libmatio.so.11" CACHE STRING "The MAT-file library loaded when a .mat file is written")
find_library(HEVSIM_MATIO_FILE NAMES ${HEVSIM_MATIO_LIBRARY} HINTS ${MATIO_LIBRARY_DIRS})
if(NOT HEVSIM_MATIO_FILE)
  message(FATAL_ERROR "${HEVSIM_MATIO_LIBRARY} not found (Debian package libmatio11): set HEVSIM_MATIO_LIBRARY to the soname of libmatio")
endif()
# The inlined Plotly.js is gzipped. zlib is linked in (libz.a, zlib1g-dev): loading libz.so
# cost the start-up ten page faults (bench/README.md). The sanitizer builds link it shared.
if(NOT HEVSIM_SANITIZE AND NOT HEVSIM_FUZZ)
  set(ZLIB_USE_STATIC_LIBS ON)
endif()
find_package(ZLIB REQUIRED)
# scripts/setup.sh installs Plotly.js from npm here; HEVSIM_PLOTLY_JS at run time overrides it.
set(HEVSIM_PLOTLY_JS "${PROJECT_SOURCE_DIR}/build/npm/node_modules/plotly.js-dist-min/plotly.min.js"
  CACHE FILEPATH "Plotly.js (plotly.min.js) inlined into the HTML reports")
add_library(hevsim_report html.cpp mat.cpp decimate.cpp figures.cpp compare_figures.cpp performance_figures.cpp dimensioning_figures.cpp optimal_figures.cpp progress.cpp)
target_compile_definitions(hevsim_report PRIVATE HEVSIM_PLOTLY_JS="${HEVSIM_PLOTLY_JS}"
  HEVSIM_MATIO_LIBRARY="${HEVSIM_MATIO_LIBRARY}")
target_include_directories(hevsim_report SYSTEM PRIVATE ${MATIO_INCLUDE_DIRS})
target_include_directories(hevsim_report PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(hevsim_report PUBLIC hevsim_sim hevsim_scenarios hevsim_optimal hevsim_io nlohmann_json::nlohmann_json
  PRIVATE ZLIB::ZLIB ${CMAKE_DL_LIBS} fmt::fmt-header-only hevsim_warnings)
add_subdirectory(tests)
