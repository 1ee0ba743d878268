# The optimal fuel bound: backward dynamic programming over a drive cycle (hevsim optimal).
find_package(Threads REQUIRED)
add_library(hevsim_optimal dp.cpp compare.cpp ecms_tuning.cpp replay.cpp comparison.cpp)
target_include_directories(hevsim_optimal PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(hevsim_optimal PUBLIC hevsim_hybrid hevsim_sim hevsim_scenarios hevsim_cycle hevsim_io
  nlohmann_json::nlohmann_json PRIVATE fmt::fmt-header-only Threads::Threads hevsim_warnings)
add_subdirectory(tests)
