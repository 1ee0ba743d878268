# The executable: main.cpp plus one cmd_*.cpp per subcommand (each registers itself).
file(GLOB HEVSIM_COMMAND_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cpp)
add_executable(hevsim main.cpp ${HEVSIM_COMMAND_SOURCES})
target_link_libraries(hevsim PRIVATE hevsim_io hevsim_transmission hevsim_vehicle hevsim_sim hevsim_scenarios hevsim_optimal hevsim_report CLI11::CLI11 nlohmann_json::nlohmann_json fmt::fmt-header-only hevsim_warnings)
# One translation unit: CLI11 defines its validators (ExistingFile, Number, ...) as constants in
# every file that includes it, and each file's static initialisation touches pages of its own:
# built as one, the front end initialises them once (bench/README.md, start-up).
set_target_properties(hevsim PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}
  UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 0)
# The C++ runtime linked in (and fmt header-only): the dynamic loader's symbol lookups and
# relocations for libstdc++ and libfmt were about half of every start-up (bench/README.md). Not
# position-independent: a PIE's 4 500 relative relocations write into pages the start-up would
# not touch otherwise, and every page touched is a page fault. The sanitizer builds keep the
# shared runtime their interceptors expect.
if(NOT HEVSIM_SANITIZE AND NOT HEVSIM_FUZZ)
  target_link_options(hevsim PRIVATE -static-libstdc++ -static-libgcc -no-pie)
endif()
add_subdirectory(tests)
