hevsim_add_tests(report_mat_test SOURCES mat_test.cpp LIBS hevsim_report PkgConfig::MATIO)

if(HEVSIM_BUILD_TESTS)
  # The browser test: `hevsim cycle --report` writes a report, Debian's chromium (driven by
  # playwright-core from npm, both installed by scripts/setup.sh) opens it from disk.
  find_program(HEVSIM_NODE node)
  set(HEVSIM_NODE_MODULES "${PROJECT_SOURCE_DIR}/build/npm/node_modules" CACHE PATH "npm packages for the browser test (playwright-core)")
  set(browser_dir ${CMAKE_CURRENT_BINARY_DIR}/browser)
  set(cycle_plots run-speed run-soc run-mode run-engine-speed run-machine-torque run-machine-power run-battery-power
      run-engine-map run-variogram run-socogram-1 run-socogram-2 run-socogram-3 run-generator-envelope
      run-traction-motor-envelope run-generator-histogram run-traction-motor-histogram run-battery-histogram run-energy-flow)
  string(REPLACE ";" "," cycle_plots "${cycle_plots}")
  add_test(NAME report_browser_generate
    COMMAND hevsim cycle reference-hev nedc --report ${browser_dir}/cycle.html --mat ${browser_dir}/cycle.mat)
  set_tests_properties(report_browser_generate PROPERTIES FIXTURES_SETUP report_browser)
  if(HEVSIM_NODE)
    add_test(NAME report_browser
      COMMAND ${HEVSIM_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/browser_test.js ${HEVSIM_NODE_MODULES}
              ${browser_dir}/cycle.html ${browser_dir}/cycle.png ${cycle_plots})
  else()
    add_test(NAME report_browser COMMAND sh -c "echo 'node not found: run scripts/setup.sh' >&2; exit 1")
  endif()
  set_tests_properties(report_browser PROPERTIES FIXTURES_REQUIRED report_browser TIMEOUT 120)
endif()
