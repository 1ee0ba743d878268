# What every architecture's run shares: the run loop, the run options, summary and checks,
# the energy audit and the recorded time series.
add_library(hevsim_sim run.cpp drivability.cpp energy_audit.cpp time_series.cpp)
target_include_directories(hevsim_sim PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(hevsim_sim PUBLIC hevsim_cycle hevsim_transmission hevsim_driver hevsim_io
  hevsim_numerics nlohmann_json::nlohmann_json PRIVATE fmt::fmt-header-only hevsim_warnings)
add_subdirectory(tests)
