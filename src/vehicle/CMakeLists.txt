# Vehicles: vehicle.toml and its component files into parameter structs; key figures.
add_library(hevsim_vehicle vehicle.cpp)
target_include_directories(hevsim_vehicle PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(hevsim_vehicle PUBLIC hevsim_components hevsim_transmission hevsim_hybrid_control hevsim_conventional_calibration hevsim_driver hevsim_io nlohmann_json::nlohmann_json PRIVATE hevsim_warnings)
add_subdirectory(tests)
