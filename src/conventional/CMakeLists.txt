# The conventional car: its calibration (below the vehicle description, which loads it), the
# simulated vehicle, its control (gear lever, clutch, idle governor) and its step.
add_library(hevsim_conventional_calibration calibration.cpp)
target_include_directories(hevsim_conventional_calibration PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(hevsim_conventional_calibration PUBLIC hevsim_numerics hevsim_io hevsim_transmission
  PRIVATE hevsim_warnings)
add_library(hevsim_conventional vehicle.cpp control.cpp simulation.cpp sample.cpp)
target_include_directories(hevsim_conventional PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(hevsim_conventional PUBLIC hevsim_sim hevsim_vehicle hevsim_components hevsim_conventional_calibration
  PRIVATE fmt::fmt-header-only hevsim_warnings)
add_subdirectory(tests)
