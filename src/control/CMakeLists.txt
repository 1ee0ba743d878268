add_library(hevsim_control calibration.cpp variogram.cpp speed_controller.cpp control_unit.cpp)
target_include_directories(hevsim_control PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(hevsim_control PUBLIC hevsim_numerics hevsim_io PRIVATE hevsim_warnings)
add_subdirectory(tests)
