add_library(hevsim_sim hybrid_vehicle.cpp simulation.cpp energy_audit.cpp time_series.cpp
  conventional_vehicle.cpp conventional_control.cpp conventional_simulation.cpp)
target_include_directories(hevsim_sim PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(hevsim_sim PUBLIC hevsim_vehicle hevsim_components hevsim_cycle hevsim_transmission hevsim_control
  hevsim_driver hevsim_io nlohmann_json::nlohmann_json PRIVATE fmt::fmt hevsim_warnings)
add_subdirectory(tests)
