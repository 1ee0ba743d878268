hevsim_add_tests(vehicle_tests SOURCES vehicle_test.cpp LIBS hevsim_vehicle)

if(HEVSIM_BUILD_TESTS)
  # The `hevsim check` command itself, on a copy of the shipped data (with empty placeholders for
  # transmission and control files not shipped yet) and on a bad vehicle.
  set(check_data ${CMAKE_CURRENT_BINARY_DIR}/check-data)
  add_test(NAME cli_check_prepare_data
    COMMAND ${CMAKE_COMMAND} -DSOURCE=${HEVSIM_DATA_DIR} -DDEST=${check_data} -P ${CMAKE_CURRENT_SOURCE_DIR}/prepare_check_data.cmake)
  set_tests_properties(cli_check_prepare_data PROPERTIES FIXTURES_SETUP check_data)
  add_test(NAME cli_check_reference_hev_json COMMAND $<TARGET_FILE:hevsim> check reference-hev --json)
  set_tests_properties(cli_check_reference_hev_json PROPERTIES FIXTURES_REQUIRED check_data
    ENVIRONMENT HEVSIM_DATA=${check_data}
    PASS_REGULAR_EXPRESSION "\"peak_power_kw\": 95\\.9")
  add_test(NAME cli_check_bad_vehicle
    COMMAND ${CMAKE_COMMAND} -DHEVSIM=$<TARGET_FILE:hevsim> "-DARGS=check,${check_data}/vehicles/bad-mass/vehicle.toml"
            "-DEXPECT=vehicle.toml:[0-9]+: body.test_mass_kg: expected a number in \\[100, 100000\\], found the number -1700"
            -P ${PROJECT_SOURCE_DIR}/cmake/expect_error.cmake)
  set_tests_properties(cli_check_bad_vehicle PROPERTIES FIXTURES_REQUIRED check_data)
endif()
