cmake_minimum_required(VERSION 3.25)
project(hevsim VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()

option(HEVSIM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(HEVSIM_BUILD_TESTS "Build the unit tests" ON)
option(HEVSIM_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(HEVSIM_FUZZ "Build the libFuzzer targets (clang++ only; every library with fuzzer coverage, ASan and UBSan)" OFF)

include(cmake/warnings.cmake)
include(cmake/python.cmake)

find_package(fmt REQUIRED)  # used as fmt::fmt-header-only: one shared library fewer at start-up
find_package(nlohmann_json REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
if(HEVSIM_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()

# Data shipped with the product: the executable finds it next to the source tree
# (HEVSIM_DATA_DIR at build time) or through the HEVSIM_DATA environment variable.
set(HEVSIM_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}/data")

add_subdirectory(src)
if(HEVSIM_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
