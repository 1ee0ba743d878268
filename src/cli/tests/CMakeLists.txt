if(HEVSIM_BUILD_TESTS)
  # Every numeric option refuses NaN, infinities, non-decimal text and values out of its range at
  # parse time, naming the option, with exit code 2 and before anything is loaded or run.
  # Each case: "name|args separated by @|expected message".
  foreach(case
      "cycle_soc_nan|cycle@reference-hev@nedc@--soc-start@nan|--soc-start: expected a plain decimal number in 0 \\.\\. 1, found \"nan\""
      "cycle_soc_hex|cycle@reference-hev@nedc@--soc-start@0x1p-1|--soc-start: expected a plain decimal"
      "cycle_soc_range|cycle@reference-hev@nedc@--soc-start@1.5|--soc-start: expected a number in 0 \\.\\. 1, found 1\\.5"
      "cycle_dt_nan|cycle@reference-hev@nedc@--dt-s@nan|--dt-s: expected a plain decimal number in"
      "cycle_dt_large|cycle@reference-hev@nedc@--dt-s@0.5|--dt-s: expected a number in .* s, found 0\\.5"
      "cycle_dt_small|cycle@reference-hev@nedc@--dt-s@1e-5|--dt-s: expected a number in"
      "cycle_mass_nan|cycle@reference-hev@nedc@--mass-kg@nan|--mass-kg: expected a plain decimal"
      "cycle_mass_huge|cycle@reference-hev@nedc@--mass-kg@1e9|--mass-kg: expected a number in 100 \\.\\. 100000 kg"
      "cycle_temp_nan|cycle@reference-hev@nedc@--engine-temp-c@nan|--engine-temp-c: expected a plain decimal"
      "cycle_temp_inf|cycle@reference-hev@nedc@--engine-temp-c@inf|--engine-temp-c: expected a plain decimal"
      "cycle_repeat_zero|cycle@reference-hev@nedc@--repeat@0|--repeat: expected a whole number in 1 \\.\\. 1000"
      "cycle_repeat_fraction|cycle@reference-hev@nedc@--repeat@1.5|--repeat: expected a whole number"
      "perf_grade_speed_nan|perf@reference-hev@grade@--speed@nan|--speed: expected a plain decimal"
      "perf_accel_to_nan|perf@reference-hev@accel@--to@nan|--to: expected a plain decimal"
      "perf_accel_from_neg|perf@reference-hev@accel@--from=-5|--from: expected a number in 0 \\.\\. 300 km/h"
      "perf_dt_inf|perf@reference-hev@takeoff@--dt-s@inf|--dt-s: expected a plain decimal"
      "perf_mass_nan|perf@reference-hev@takeoff@--mass-kg@nan|--mass-kg: expected a plain decimal"
      "perf_soc_nan|perf@reference-hev@takeoff@--soc-start@nan|--soc-start: expected a plain decimal"
      "perf_temp_nan|perf@reference-hev@takeoff@--engine-temp-c@nan|--engine-temp-c: expected a plain decimal"
      "transmission_radius|transmission@reference-hev@--wheel-radius-m=-1|--wheel-radius-m: expected a number in 0\\.1 \\.\\. 2 m, found -1"
      "transmission_kmh|transmission@reference-hev@--vehicle-kmh=-100|--vehicle-kmh: expected a number in"
      "transmission_rpm_nan|transmission@reference-hev@--engine-rpm@nan|--engine-rpm: expected a plain decimal"
      "fuel_soc_list_nan|fuel@reference-hev@nedc@--soc@0.5,nan|--soc: expected a plain decimal number in 0\\.01 \\.\\. 0\\.99, found \"nan\""
      "fuel_temp_nan|fuel@reference-hev@nedc@--engine-temp-c@nan|--engine-temp-c: expected a plain decimal"
      "fuel_soc_tol_nan|fuel@reference-hev@nedc@--soc-tolerance@nan|--soc-tolerance: expected a plain decimal"
      "fuel_max_repeats|fuel@reference-hev@nedc@--max-repeats@1e3|--max-repeats: expected a whole number"
      "fuel_mc_soc_nan|fuel@reference-hev@nedc@--multicycle-soc@nan|--multicycle-soc: expected a plain decimal"
      "fuel_bal_tol_neg|fuel@reference-hev@nedc@--balanced-tolerance=-1|--balanced-tolerance: expected a number in"
      "fuel_dt_nan|fuel@reference-hev@nedc@--dt-s@nan|--dt-s: expected a plain decimal"
      "fuel_mass_nan|fuel@reference-hev@nedc@--mass-kg@nan|--mass-kg: expected a plain decimal"
      "compare_dt_nan|compare@reference-hev@--dt-s@nan|--dt-s: expected a plain decimal"
      "sweep_threads_neg|sweep@${HEVSIM_DATA_DIR}/sweeps/example.toml@--threads=-1|--threads: expected a whole number in 1 \\.\\. 1024")
    string(REPLACE "|" ";" parts "${case}")
    list(GET parts 0 name)
    list(GET parts 1 args)
    list(GET parts 2 expect)
    add_test(NAME cli_option_${name}
      COMMAND ${CMAKE_COMMAND} -DHEVSIM=$<TARGET_FILE:hevsim> "-DARGS=${args}" -DARGS_SEP=@ "-DEXPECT=${expect}"
              -P ${PROJECT_SOURCE_DIR}/cmake/expect_error.cmake)
    set_tests_properties(cli_option_${name} PROPERTIES TIMEOUT 10)
  endforeach()
endif()

if(HEVSIM_BUILD_TESTS)
  # The bad-input corpus (data/tests/bad_inputs/*.case): each case breaks one file of a copy of
  # the shipped data and requires exit code 2 with its file:line: key message.
  file(GLOB bad_input_cases CONFIGURE_DEPENDS ${HEVSIM_DATA_DIR}/tests/bad_inputs/*.case)
  foreach(case_file ${bad_input_cases})
    get_filename_component(case_name ${case_file} NAME_WE)
    add_test(NAME bad_input_${case_name}
      COMMAND ${CMAKE_COMMAND} -DHEVSIM=$<TARGET_FILE:hevsim> -DDATA=${HEVSIM_DATA_DIR} -DCASE=${case_file}
              -DWORK=${CMAKE_CURRENT_BINARY_DIR}/bad_inputs/${case_name} -P ${PROJECT_SOURCE_DIR}/cmake/bad_input_case.cmake)
    set_tests_properties(bad_input_${case_name} PROPERTIES TIMEOUT 60)
  endforeach()
endif()

if(HEVSIM_BUILD_TESTS)
  # hevsim perf on the conventional car: every test but the traction diagrams runs and prints its
  # figure (the figures themselves: scenarios/tests/conventional_performance_test.cpp).
  foreach(case
      "accel|accel@--from@0@--to@100|time [0-9.]+ s, distance"
      "top_speed|top-speed|top speed [0-9.]+ km/h"
      "grade|grade|largest grade held: [0-9.]+ %"
      "takeoff|takeoff|largest take-off grade: [0-9.]+ %")
    string(REPLACE "|" ";" parts "${case}")
    list(GET parts 0 name)
    list(GET parts 1 args)
    list(GET parts 2 expect)
    string(REPLACE "@" ";" args "${args}")
    add_test(NAME cli_perf_conventional_${name} COMMAND hevsim perf conventional-120kw ${args})
    set_tests_properties(cli_perf_conventional_${name} PROPERTIES PASS_REGULAR_EXPRESSION "${expect}" TIMEOUT 60)
  endforeach()
  # What the conventional car cannot do is refused by name, with a data error (exit code 2).
  foreach(case
      "traction|perf@conventional-120kw@traction|is a conventional car. the traction diagrams run a power-split hybrid"
      "report|perf@conventional-120kw@takeoff@--report@never.html|--report: conventional-120kw is a conventional car")
    string(REPLACE "|" ";" parts "${case}")
    list(GET parts 0 name)
    list(GET parts 1 args)
    list(GET parts 2 expect)
    add_test(NAME cli_perf_conventional_refuses_${name}
      COMMAND ${CMAKE_COMMAND} -DHEVSIM=$<TARGET_FILE:hevsim> "-DARGS=${args}" -DARGS_SEP=@ "-DEXPECT=${expect}"
              -P ${PROJECT_SOURCE_DIR}/cmake/expect_error.cmake)
    set_tests_properties(cli_perf_conventional_refuses_${name} PROPERTIES TIMEOUT 10)
  endforeach()
  # An interrupted study (SIGINT, SIGTERM mid-run) removes its staging folder and temporary
  # files and leaves the earlier study in its folder untouched.
  add_test(NAME cli_interrupted_study
    COMMAND bash ${PROJECT_SOURCE_DIR}/cmake/interrupted_study.sh $<TARGET_FILE:hevsim>
            ${CMAKE_CURRENT_BINARY_DIR}/interrupted_study)
  set_tests_properties(cli_interrupted_study PROPERTIES TIMEOUT 900 LABELS study)
  # Interrupted before any temporary output exists, a run dies of the signal all the same.
  add_test(NAME cli_interrupted_run COMMAND bash ${PROJECT_SOURCE_DIR}/cmake/interrupted_run.sh $<TARGET_FILE:hevsim>)
  set_tests_properties(cli_interrupted_run PROPERTIES TIMEOUT 60)
endif()

if(HEVSIM_BUILD_TESTS)
  # The front end builds only the subcommand the command line names (main.cpp), so each
  # registration carries its subcommand's name: `--help` builds them all and fails (exit 3) if a
  # registered name is not the one its subcommand adds; a named subcommand gets its own options.
  add_test(NAME cli_help_lists_every_subcommand COMMAND hevsim --help)
  set_tests_properties(cli_help_lists_every_subcommand PROPERTIES TIMEOUT 10 PASS_REGULAR_EXPRESSION
    "list.*check.*cycle.*fuel.*optimal.*perf.*transmission.*study.*compare.*sweep")
  foreach(sub list check cycle fuel optimal perf transmission study compare sweep)
    add_test(NAME cli_help_of_${sub} COMMAND hevsim ${sub} --help)
    set_tests_properties(cli_help_of_${sub} PROPERTIES TIMEOUT 10 PASS_REGULAR_EXPRESSION "Usage: .*hevsim ${sub}")
  endforeach()
endif()
