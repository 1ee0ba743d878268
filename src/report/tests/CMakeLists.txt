hevsim_add_tests(report_mat_test SOURCES mat_test.cpp LIBS hevsim_report PkgConfig::MATIO)

if(HEVSIM_BUILD_TESTS)
  # The browser test: `hevsim cycle --report` writes a report, Debian's chromium (driven by
  # playwright-core from npm, both installed by scripts/setup.sh) opens it from disk.
  find_program(HEVSIM_NODE node)
  set(HEVSIM_NODE_MODULES "${PROJECT_SOURCE_DIR}/build/npm/node_modules" CACHE PATH "npm packages for the browser test (playwright-core)")
  set(browser_dir ${CMAKE_CURRENT_BINARY_DIR}/browser)
  set(cycle_plots run-speed run-soc run-mode run-engine-speed run-machine-torque run-machine-power run-battery-power
      run-engine-map run-variogram run-speed-ratio run-socogram-1 run-socogram-2 run-socogram-3 run-generator-envelope
      run-traction-motor-envelope run-generator-histogram run-traction-motor-histogram run-battery-histogram run-energy-flow)
  string(REPLACE ";" "," cycle_plots "${cycle_plots}")
  add_test(NAME report_browser_generate
    COMMAND hevsim cycle reference-hev nedc --report ${browser_dir}/cycle.html --mat ${browser_dir}/cycle.mat)
  # The study's other plots, from the single commands (the whole study is too long for a test).
  add_test(NAME report_browser_generate_fuel
    COMMAND hevsim fuel reference-hev ec-highway --method regression --soc 0.5,0.7 --report ${browser_dir}/fuel.html)
  add_test(NAME report_browser_generate_traction
    COMMAND hevsim perf reference-hev traction --report ${browser_dir}/traction.html)
  set_tests_properties(report_browser_generate report_browser_generate_fuel report_browser_generate_traction
    PROPERTIES FIXTURES_SETUP report_browser)
  foreach(case "cycle|${cycle_plots}" "fuel|fuel-regression-ec-highway" "traction|traction-pedal,traction-soc")
    string(REPLACE "|" ";" parts "${case}")
    list(GET parts 0 name)
    list(GET parts 1 plots)
    set(test report_browser_${name})
    if(HEVSIM_NODE)
      add_test(NAME ${test}
        COMMAND ${HEVSIM_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/browser_test.js ${HEVSIM_NODE_MODULES}
                ${browser_dir}/${name}.html ${browser_dir}/${name}.png ${plots})
    else()
      add_test(NAME ${test} COMMAND sh -c "echo 'node not found: run scripts/setup.sh' >&2; exit 1")
    endif()
    # One browser at a time: two cores.
    set_tests_properties(${test} PROPERTIES FIXTURES_REQUIRED report_browser TIMEOUT 120 RESOURCE_LOCK chromium)
  endforeach()

  # Bad input: clear errors, non-zero exit, nothing half-written.
  add_test(NAME report_cli_missing_plotly
    COMMAND ${CMAKE_COMMAND} -E env HEVSIM_PLOTLY_JS=/no/such/plotly.min.js
            $<TARGET_FILE:hevsim> cycle reference-hev eudc --report ${browser_dir}/never.html)
  set_tests_properties(report_cli_missing_plotly PROPERTIES WILL_FAIL ON)
  add_test(NAME report_cli_missing_plotly_message
    COMMAND ${CMAKE_COMMAND} -E env HEVSIM_PLOTLY_JS=/no/such/plotly.min.js
            $<TARGET_FILE:hevsim> cycle reference-hev eudc --report ${browser_dir}/never.html)
  set_tests_properties(report_cli_missing_plotly_message PROPERTIES
    PASS_REGULAR_EXPRESSION "Plotly.js not found at '/no/such/plotly.min.js': run scripts/setup.sh")
  add_test(NAME report_cli_study_conventional COMMAND hevsim study conventional-96kw --out ${browser_dir}/never)
  set_tests_properties(report_cli_study_conventional PROPERTIES WILL_FAIL ON)
  add_test(NAME report_cli_perf_report_accel COMMAND hevsim perf reference-hev accel --report ${browser_dir}/never.html)
  set_tests_properties(report_cli_perf_report_accel PROPERTIES WILL_FAIL ON)
endif()
