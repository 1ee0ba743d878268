# Component models (engine, electric machine, battery, body) and their data loaders.
add_library(hevsim_components engine.cpp machine.cpp battery.cpp body.cpp
  load_engine.cpp load_machine.cpp load_battery.cpp load_body.cpp)
target_include_directories(hevsim_components PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(hevsim_components PUBLIC hevsim_numerics hevsim_io PRIVATE hevsim_warnings)
add_subdirectory(tests)
