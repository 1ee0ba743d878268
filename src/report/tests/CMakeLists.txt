hevsim_add_tests(report_mat_test SOURCES mat_test.cpp LIBS hevsim_report PkgConfig::MATIO)
hevsim_add_tests(report_html_test SOURCES html_test.cpp LIBS hevsim_report ZLIB::ZLIB)
hevsim_add_tests(report_decimate_test SOURCES decimate_test.cpp LIBS hevsim_report)
hevsim_add_tests(report_optimal_test SOURCES optimal_report_test.cpp LIBS hevsim_report)
if(TARGET report_optimal_test)
  target_compile_definitions(report_optimal_test PRIVATE HEVSIM_COARSE_GRID="${PROJECT_SOURCE_DIR}/src/optimal/tests/coarse_grid.toml")
endif()

if(HEVSIM_BUILD_TESTS)
  # The browser test: `hevsim cycle --report` writes a report, Debian's chromium (driven by
  # playwright-core from npm, both installed by scripts/setup.sh) opens it from disk.
  find_program(HEVSIM_NODE node)
  set(HEVSIM_NODE_MODULES "${PROJECT_SOURCE_DIR}/build/npm/node_modules" CACHE PATH "npm packages for the browser test (playwright-core)")
  set(browser_dir ${CMAKE_CURRENT_BINARY_DIR}/browser)
  # The plots every run section draws (report/figures.h), by prefix.
  set(series speed pedal mode engine-speed machine-torque machine-power battery-power soc)
  set(maps engine-map variogram speed-ratio)
  set(duty generator-envelope traction-motor-envelope generator-histogram traction-motor-histogram battery-histogram)
  function(hevsim_plot_ids out prefix)
    set(ids)
    foreach(id ${ARGN})
      list(APPEND ids ${prefix}-${id})
    endforeach()
    set(${out} ${ids} PARENT_SCOPE)
  endfunction()
  hevsim_plot_ids(cycle_plots run ${series} ${maps} socogram-1 socogram-2 socogram-3 ${duty} energy-flow)
  hevsim_plot_ids(accel_plots accel ${series} ${maps} ${duty})
  hevsim_plot_ids(top_speed_plots top-speed ${series} power balance ${maps})
  hevsim_plot_ids(grade_plots grade trials ${series} ${maps} ${duty})
  hevsim_plot_ids(takeoff_plots takeoff trials ${series} ${maps} ${duty})
  foreach(v cycle accel top_speed grade takeoff)
    string(REPLACE ";" "," ${v}_plots "${${v}_plots}")
  endforeach()

  add_test(NAME report_browser_generate
    COMMAND hevsim cycle reference-hev nedc --report ${browser_dir}/cycle.html --mat ${browser_dir}/cycle.mat)
  # The study's other plots, from the single commands.
  add_test(NAME report_browser_generate_fuel
    COMMAND hevsim fuel reference-hev ec-highway --method regression --soc 0.5,0.7 --report ${browser_dir}/fuel.html)
  add_test(NAME report_browser_generate_traction
    COMMAND hevsim perf reference-hev traction --report ${browser_dir}/traction.html)
  # The single performance tests' reports (hevsim perf VEHICLE TEST --report).
  add_test(NAME report_browser_generate_accel
    COMMAND hevsim perf reference-hev accel --from 0 --to 100 --report ${browser_dir}/accel.html)
  add_test(NAME report_browser_generate_top_speed
    COMMAND hevsim perf reference-hev top-speed --report ${browser_dir}/top_speed.html)
  add_test(NAME report_browser_generate_grade
    COMMAND hevsim perf reference-hev grade --speed 90 --report ${browser_dir}/grade.html)
  add_test(NAME report_browser_generate_takeoff
    COMMAND hevsim perf reference-hev takeoff --report ${browser_dir}/takeoff.html)
  # The comparison report: two cars, two fuel entries; its bar charts draw one bar per car and
  # category (fuel 2 x 2; differences 1 x (2 + 5 performance figures); accelerations 2 x 2;
  # top speed 2 x 1; gradients 2 x 2).
  add_test(NAME report_browser_generate_compare
    COMMAND hevsim compare reference-hev conventional-120kw --cycles ec-city ec-highway --report ${browser_dir}/compare.html)
  set(compare_plots compare-fuel compare-difference compare-acceleration compare-top-speed compare-gradient)
  set(compare_bars compare-fuel=4 compare-difference=7 compare-acceleration=4 compare-top-speed=2 compare-gradient=4)
  string(REPLACE ";" "," compare_plots "${compare_plots}")
  string(REPLACE ";" "," compare_bars "${compare_bars}")
  set(generated cycle fuel traction accel top_speed grade takeoff compare)
  set_tests_properties(report_browser_generate report_browser_generate_fuel report_browser_generate_traction
    report_browser_generate_accel report_browser_generate_top_speed report_browser_generate_grade
    report_browser_generate_takeoff report_browser_generate_compare PROPERTIES FIXTURES_SETUP report_browser)
  set(cases "cycle|${cycle_plots}" "fuel|fuel-regression-ec-highway" "traction|traction-pedal,traction-soc"
      "accel|${accel_plots}" "top_speed|${top_speed_plots}" "grade|${grade_plots}" "takeoff|${takeoff_plots}"
      "compare|${compare_plots}|${compare_bars}")
  # hevsim optimal --report (written by cli_optimal_text, src/optimal/tests): its four plots, the
  # fuel bars one per strategy (DP, rule-based, ECMS tuned, ECMS adaptive).
  set(optimal_plots optimal-soc,optimal-engine-map,optimal-mode-use,optimal-fuel)
  list(APPEND cases "optimal|${optimal_plots}|optimal-fuel=4")

  # The whole study report (hevsim study reference-hev: the NEDC run, the fuel matrix, the
  # performance summary, traction, the dimensioning runs), every plot it lists. It takes
  # about 15 s in a Release build but several minutes under the sanitizers, so it is defined
  # only when not sanitized (scripts/test.sh's build-asan, -DHEVSIM_SANITIZE=ON, leaves it out;
  # the sanitized build still runs every report builder through the single commands above).
  if(NOT HEVSIM_SANITIZE)
    set(fuel_names ec-city ec-highway ec-combined us-city us-highway us06 wltc3b)
    set(dim_runs cycle-nedc cycle-wltc3b cycle-us06 accel-0-100 accel-80-120)
    hevsim_plot_ids(study_plots cycle ${series} ${maps} socogram-1 socogram-2 socogram-3 ${duty} energy-flow)
    hevsim_plot_ids(fuel_plots fuel-regression ${fuel_names})
    hevsim_plot_ids(multicycle_plots fuel-multicycle ${fuel_names})
    list(APPEND study_plots ${fuel_plots} ${multicycle_plots} traction-pedal traction-soc)
    # The comparison with the two shipped conventional cars: 3 cars, 6 fuel figures, 5 performance figures.
    list(APPEND study_plots compare-fuel compare-difference compare-acceleration compare-top-speed compare-gradient)
    set(study_bars compare-fuel=18,compare-difference=22,compare-acceleration=6,compare-top-speed=3,compare-gradient=6)
    # The optimal-bound sections on the NEDC and the FTP-75 (on the coarse grid of the optimal
    # tests, which keeps the study within its time here; the bars: one per strategy).
    set(optimal_grid ${PROJECT_SOURCE_DIR}/src/optimal/tests/coarse_grid.toml)
    foreach(c nedc ftp75)
      hevsim_plot_ids(optimal_study_plots optimal-${c} soc engine-map mode-use fuel)
      list(APPEND study_plots ${optimal_study_plots})
      string(APPEND study_bars ",optimal-${c}-fuel=4")
    endforeach()
    foreach(run ${dim_runs})
      hevsim_plot_ids(dim_plots dim-${run} speed generator-envelope traction-motor-envelope battery-power
                      generator-histogram traction-motor-histogram battery-histogram)
      list(APPEND study_plots ${dim_plots})
    endforeach()
    string(REPLACE ";" "," study_plots "${study_plots}")
    add_test(NAME report_browser_generate_study
      COMMAND hevsim study reference-hev --out ${browser_dir}/study --optimal-grid ${optimal_grid})
    set_tests_properties(report_browser_generate_study PROPERTIES FIXTURES_SETUP report_browser_study TIMEOUT 600
      LABELS study)
    list(APPEND cases "study|${study_plots}|${study_bars}")
    # The study's report stays light: the series decimated for display, Plotly.js gzipped.
    add_test(NAME report_study_size
      COMMAND ${CMAKE_COMMAND} -DFILE=${browser_dir}/study/report.html -DMAX_BYTES=5000000
              -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_file_smaller.cmake)
    set_tests_properties(report_study_size PROPERTIES FIXTURES_REQUIRED report_browser_study)
    # Its optimal sections for the NEDC and the FTP-75, each figure with one series per strategy.
    foreach(c nedc ftp75)
      add_test(NAME report_study_optimal_${c}
        COMMAND ${CMAKE_COMMAND} -DREPORT=${browser_dir}/study/report.html
                -DFIGURES=optimal-${c}-soc,optimal-${c}-engine-map,optimal-${c}-mode-use,optimal-${c}-fuel
                "-DSERIES=DP,rule-based,ECMS tuned,ECMS adaptive" -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_report_series.cmake)
      set_tests_properties(report_study_optimal_${c} PROPERTIES FIXTURES_REQUIRED report_browser_study)
    endforeach()
  endif()

  foreach(case ${cases})
    string(REPLACE "|" ";" parts "${case}")
    list(GET parts 0 name)
    list(GET parts 1 plots)
    set(bars "")
    list(LENGTH parts nparts)
    if(nparts GREATER 2)
      list(GET parts 2 bars)
    endif()
    set(test report_browser_${name})
    set(html ${browser_dir}/${name}.html)
    set(fixture report_browser)
    set(timeout 120)
    if(name STREQUAL "study")
      set(html ${browser_dir}/study/report.html)
      set(fixture report_browser_study)
      set(timeout 300)
    elseif(name STREQUAL "optimal")
      set(html ${PROJECT_BINARY_DIR}/src/optimal/tests/cli_optimal_report.html)
      set(fixture optimal_report)
    endif()
    if(HEVSIM_NODE)
      add_test(NAME ${test}
        COMMAND ${HEVSIM_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/browser_test.js ${HEVSIM_NODE_MODULES}
                ${html} ${browser_dir}/${name}.png ${plots} ${bars})
    else()
      add_test(NAME ${test} COMMAND sh -c "echo 'node not found: run scripts/setup.sh' >&2; exit 1")
    endif()
    # One browser at a time: two cores.
    set_tests_properties(${test} PROPERTIES FIXTURES_REQUIRED ${fixture} TIMEOUT ${timeout} RESOURCE_LOCK chromium)
  endforeach()

  # The performance tests' reports open with their key figures, before any plot.
  foreach(name accel top_speed grade takeoff)
    add_test(NAME report_key_figures_first_${name}
      COMMAND ${CMAKE_COMMAND} -DREPORT=${browser_dir}/${name}.html -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_key_figures_first.cmake)
    set_tests_properties(report_key_figures_first_${name} PROPERTIES FIXTURES_REQUIRED report_browser)
  endforeach()

  # Bad input: clear errors, non-zero exit, nothing half-written.
  # A missing Plotly.js: exit code 2 and the way out, before any run (cycle and perf alike).
  foreach(case "missing_plotly|cycle,reference-hev,eudc" "perf_report_missing_plotly|perf,reference-hev,accel")
    string(REPLACE "|" ";" parts "${case}")
    list(GET parts 0 name)
    list(GET parts 1 args)
    add_test(NAME report_cli_${name}
      COMMAND ${CMAKE_COMMAND} -E env HEVSIM_PLOTLY_JS=/no/such/plotly.min.js
              ${CMAKE_COMMAND} -DHEVSIM=$<TARGET_FILE:hevsim> "-DARGS=${args},--report,${browser_dir}/never.html"
              "-DEXPECT=Plotly.js not found at '/no/such/plotly.min.js': run scripts/setup.sh"
              -P ${PROJECT_SOURCE_DIR}/cmake/expect_error.cmake)
  endforeach()
  # libmatio is loaded only for a .mat export: missing, it is an error before the run, naming it.
  add_test(NAME report_cli_missing_matio
    COMMAND ${CMAKE_COMMAND} -E env HEVSIM_MATIO_LIBRARY=libno-such-matio.so.1
            ${CMAKE_COMMAND} -DHEVSIM=$<TARGET_FILE:hevsim> "-DARGS=cycle,reference-hev,eudc,--mat,${browser_dir}/never.mat"
            "-DEXPECT=cannot load the MAT-file library libno-such-matio\\.so\\.1 .*Debian package libmatio11"
            -P ${PROJECT_SOURCE_DIR}/cmake/expect_error.cmake)
  add_test(NAME report_cli_study_conventional COMMAND hevsim study conventional-96kw --out ${browser_dir}/never)
  set_tests_properties(report_cli_study_conventional PROPERTIES WILL_FAIL ON)
  # A dimensioning definition naming a key the vehicle does not have: its file, line and key;
  # --lift-limits on a conventional car (no machines to lift); --dimensioning alone.
  set(bad_dim ${HEVSIM_DATA_DIR}/tests/bad_dimensioning/unknown_key.toml)
  foreach(case
      "dimensioning_unknown_key|cycle;reference-hev;nedc;--lift-limits;--dimensioning;${bad_dim}|unknown_key\\.toml:4: scale\\.\"traction_motor\\.peak_torque_newton_metres\": unknown path: no key"
      "perf_dimensioning_unknown_key|perf;reference-hev;--lift-limits;--dimensioning;${bad_dim};accel|unknown_key\\.toml:4: scale\\."
      "lift_limits_conventional|cycle;conventional-96kw;nedc;--lift-limits|conventional-96kw is a conventional car"
      "dimensioning_without_lift|cycle;reference-hev;nedc;--dimensioning;${bad_dim}|--dimensioning needs --lift-limits")
    string(REPLACE "|" ";" parts "${case}")
    list(GET parts 0 name)
    list(GET parts -1 expect)
    list(REMOVE_AT parts 0 -1)
    string(REPLACE ";" "," args "${parts}")
    add_test(NAME report_cli_${name}
      COMMAND ${CMAKE_COMMAND} -DHEVSIM=$<TARGET_FILE:hevsim> "-DARGS=${args}" "-DEXPECT=${expect}"
              -P ${PROJECT_SOURCE_DIR}/cmake/expect_error.cmake)
  endforeach()
endif()
