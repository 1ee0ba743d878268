# Scenarios: what an engineer runs on a vehicle (fuel studies, performance tests,
# comparisons), built on the simulation's step loop. Each scenario is its own .cpp.
file(GLOB HEVSIM_SCENARIO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
find_package(Threads REQUIRED)
add_library(hevsim_scenarios ${HEVSIM_SCENARIO_SOURCES})
target_include_directories(hevsim_scenarios PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(hevsim_scenarios PUBLIC hevsim_hybrid hevsim_conventional hevsim_sim hevsim_vehicle hevsim_cycle hevsim_io
  nlohmann_json::nlohmann_json PRIVATE fmt::fmt-header-only Threads::Threads hevsim_warnings)
add_subdirectory(tests)
