# Drive cycles: loading, validation, interpolation and resampling of speed traces.
add_library(hevsim_cycle drive_cycle.cpp)
target_include_directories(hevsim_cycle PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(hevsim_cycle PUBLIC hevsim_numerics hevsim_io PRIVATE hevsim_warnings)
add_subdirectory(tests)
