add_library(hevsim_numerics table.cpp)
target_include_directories(hevsim_numerics PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(hevsim_numerics PRIVATE hevsim_warnings)
add_subdirectory(tests)
