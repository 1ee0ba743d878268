add_library(hevsim_hybrid_control calibration.cpp variogram.cpp speed_controller.cpp supervisor.cpp
  mode_control.cpp energy_management.cpp torque_split.cpp strategy_parts.cpp control_unit.cpp ecms.cpp)
target_include_directories(hevsim_hybrid_control PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(hevsim_hybrid_control PUBLIC hevsim_numerics hevsim_io hevsim_transmission PRIVATE hevsim_warnings)
add_subdirectory(tests)
