hevsim_add_tests(optimal_tests SOURCES dp_test.cpp ecms_test.cpp LIBS hevsim_optimal)
if(TARGET optimal_tests)
  target_compile_definitions(optimal_tests PRIVATE HEVSIM_COARSE_GRID="${PROJECT_SOURCE_DIR}/src/optimal/tests/coarse_grid.toml")
endif()

if(HEVSIM_BUILD_TESTS)
  # The command end to end on the EC city cycle with a coarse grid: the text (the bound, the
  # rule-based figure, ECMS tuned and adaptive) and --report, --json and --out.
  set(grid ${CMAKE_CURRENT_SOURCE_DIR}/coarse_grid.toml)
  set(report ${CMAKE_CURRENT_BINARY_DIR}/cli_optimal_report.html)
  add_test(NAME cli_optimal_text COMMAND $<TARGET_FILE:hevsim> optimal reference-hev ece15x4 --grid ${grid} --threads 2
    --report ${report})
  set_tests_properties(cli_optimal_text PROPERTIES FIXTURES_SETUP optimal_report
    PASS_REGULAR_EXPRESSION "DP minimum.*l/100 km.*rule-based.*gap +\\+[0-9.]+ % of the bound.*battery-corrected.*ECMS tuned.*ECMS adaptive.*ECMS factor +s = [0-9.]+ tuned by bisection")
  # The report's four figures, each with one series per strategy (the browser draws them:
  # report_browser_optimal).
  add_test(NAME cli_optimal_report_series
    COMMAND ${CMAKE_COMMAND} -DREPORT=${report}
            -DFIGURES=optimal-soc,optimal-engine-map,optimal-mode-use,optimal-fuel
            "-DSERIES=DP,rule-based,ECMS tuned,ECMS adaptive"
            -P ${PROJECT_SOURCE_DIR}/src/report/tests/expect_report_series.cmake)
  set_tests_properties(cli_optimal_report_series PROPERTIES FIXTURES_REQUIRED optimal_report)
  add_test(NAME cli_optimal_out COMMAND $<TARGET_FILE:hevsim> optimal reference-hev ece15x4 --grid ${grid}
    --no-rule-based --no-ecms --json --out ${CMAKE_CURRENT_BINARY_DIR}/cli_optimal_out)
  set_tests_properties(cli_optimal_out PROPERTIES PASS_REGULAR_EXPRESSION "\"fuel_l_per_100km\": [0-9.]+")
  add_test(NAME cli_optimal_out_files COMMAND ${CMAKE_COMMAND} -E cat
    ${CMAKE_CURRENT_BINARY_DIR}/cli_optimal_out/summary.json ${CMAKE_CURRENT_BINARY_DIR}/cli_optimal_out/trajectory.csv)
  set_tests_properties(cli_optimal_out_files PROPERTIES DEPENDS cli_optimal_out
    PASS_REGULAR_EXPRESSION "\"soc_end\".*time_s,dt_s,speed_kmh,.*battery_power_kw,soc_start,soc_end")
  # The DP's decisions replayed through the forward model.
  add_test(NAME cli_optimal_replay COMMAND $<TARGET_FILE:hevsim> optimal reference-hev ece15x4 --grid ${grid}
    --no-rule-based --no-ecms --replay)
  set_tests_properties(cli_optimal_replay PROPERTIES PASS_REGULAR_EXPRESSION "DP replay +[0-9.]+ g +[-+][0-9.]+ % of the DP's own")
  # A bad grid file: exit code 2 naming the file, the line and the key.
  add_test(NAME cli_optimal_bad_grid
    COMMAND ${CMAKE_COMMAND} -DHEVSIM=$<TARGET_FILE:hevsim>
            "-DARGS=optimal,reference-hev,ece15x4,--grid,${CMAKE_CURRENT_SOURCE_DIR}/bad_grid_step.toml"
            "-DEXPECT=bad_grid_step\\.toml:5: soc\\.step: expected a number in" -P ${PROJECT_SOURCE_DIR}/cmake/expect_error.cmake)
  # A start SOC outside the grid.
  add_test(NAME cli_optimal_bad_soc
    COMMAND ${CMAKE_COMMAND} -DHEVSIM=$<TARGET_FILE:hevsim> "-DARGS=optimal,reference-hev,ece15x4,--grid,${grid},--soc-start,0.9"
            "-DEXPECT=--soc-start: expected a SOC within the grid" -P ${PROJECT_SOURCE_DIR}/cmake/expect_error.cmake)
endif()
