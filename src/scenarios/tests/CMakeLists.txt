# One test program per scenario file: <name>_test.cpp.
file(GLOB HEVSIM_SCENARIO_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(test_source ${HEVSIM_SCENARIO_TESTS})
  get_filename_component(test_name ${test_source} NAME_WE)
  hevsim_add_tests(scenarios_${test_name} SOURCES ${test_source} LIBS hevsim_scenarios)
endforeach()
