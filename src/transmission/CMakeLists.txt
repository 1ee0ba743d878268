add_library(hevsim_transmission description.cpp transmission.cpp figures.cpp)
target_include_directories(hevsim_transmission PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(hevsim_transmission PUBLIC hevsim_io hevsim_numerics Eigen3::Eigen nlohmann_json::nlohmann_json PRIVATE hevsim_warnings)
add_subdirectory(tests)
