# One test program per scenario file: <name>_test.cpp.
file(GLOB HEVSIM_SCENARIO_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(test_source ${HEVSIM_SCENARIO_TESTS})
  get_filename_component(test_name ${test_source} NAME_WE)
  hevsim_add_tests(scenarios_${test_name} SOURCES ${test_source} LIBS hevsim_scenarios)
endforeach()

if(HEVSIM_BUILD_TESTS)
  # `hevsim cycle` on cycle files with bad rows: exit code 2 and the file:line: key message.
  set(bad_cycles ${HEVSIM_DATA_DIR}/tests/bad_cycles)
  foreach(case
      "non_monotonic_time|non_monotonic_time\\.csv:5: time_s: expected strictly increasing times"
      "negative_speed|negative_speed\\.csv:3: speed_kmh: expected a speed >= 0"
      "nan_speed|nan_speed\\.csv:4: column 2 \\(speed_kmh\\): expected a finite number"
      "missing_column|missing_column\\.csv:1: speed_kmh: missing column"
      "ragged_row|ragged_row\\.csv:3: expected 2 cells")
    string(REPLACE "|" ";" parts "${case}")
    list(GET parts 0 file)
    list(GET parts 1 expect)
    add_test(NAME cli_cycle_bad_${file}
      COMMAND ${CMAKE_COMMAND} -DHEVSIM=$<TARGET_FILE:hevsim> "-DARGS=cycle,reference-hev,${bad_cycles}/${file}.csv"
              "-DEXPECT=${expect}" -P ${PROJECT_SOURCE_DIR}/cmake/expect_error.cmake)
  endforeach()
endif()
