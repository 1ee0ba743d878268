add_library(hevsim_driver driver.cpp)
target_include_directories(hevsim_driver PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(hevsim_driver PUBLIC hevsim_io PRIVATE hevsim_warnings)
add_subdirectory(tests)
