# The power-split hybrid: its control unit (control/, below the vehicle description, which
# loads its calibration), the simulated vehicle built from the description, and its step.
add_subdirectory(control)
add_library(hevsim_hybrid vehicle.cpp simulation.cpp sample.cpp)
target_include_directories(hevsim_hybrid PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(hevsim_hybrid PUBLIC hevsim_sim hevsim_vehicle hevsim_components hevsim_hybrid_control
  PRIVATE fmt::fmt-header-only hevsim_warnings)
add_subdirectory(tests)
