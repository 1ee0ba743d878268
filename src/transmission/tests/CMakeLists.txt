hevsim_add_tests(transmission_tests SOURCES transmission_test.cpp loader_test.cpp LIBS hevsim_transmission)
# The command, run as a program (needs the hevsim executable, built from every library).
hevsim_add_tests(transmission_cli_tests SOURCES cli_test.cpp LIBS nlohmann_json::nlohmann_json)
if(TARGET transmission_cli_tests)
  target_include_directories(transmission_cli_tests PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_compile_definitions(transmission_cli_tests PRIVATE HEVSIM_EXE="$<TARGET_FILE:hevsim>")
  add_dependencies(transmission_cli_tests hevsim)
endif()
