# Warnings as errors for every hevsim target; sanitizers when asked.
add_library(hevsim_warnings INTERFACE)
if(HEVSIM_FUZZ)
  # The fuzzing build (clang): coverage for libFuzzer plus ASan and UBSan in every library, UB
  # fatal. Warnings are the GCC builds' gate (clang's set differs), so they are not errors here.
  target_compile_options(hevsim_warnings INTERFACE -fsanitize=fuzzer-no-link,address,undefined
    -fno-sanitize-recover=all -fno-omit-frame-pointer -g -fno-math-errno)
  target_link_options(hevsim_warnings INTERFACE -fsanitize=address,undefined)
else()
target_compile_options(hevsim_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Werror -Wshadow -Wconversion -Wno-sign-conversion
  -Wnon-virtual-dtor -Wold-style-cast -Wcast-align -Woverloaded-virtual -Wnull-dereference
  -Wdouble-promotion -Wimplicit-fallthrough
  -Wno-restrict  # GCC 12 reports false -Wrestrict positives inside std::string (GCC bug 105329)
  # Nothing reads errno: let sqrt and friends inline (no value changes, unlike -ffast-math).
  -fno-math-errno)
if(HEVSIM_SANITIZE)
  target_compile_options(hevsim_warnings INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  target_link_options(hevsim_warnings INTERFACE -fsanitize=address,undefined)
endif()
endif()

# hevsim_add_tests(NAME SOURCES... LIBS ...): one GoogleTest program beside the code it tests.
function(hevsim_add_tests name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  if(NOT HEVSIM_BUILD_TESTS)
    return()
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main hevsim_warnings)
  target_compile_definitions(${name} PRIVATE HEVSIM_TEST_DATA_DIR="${HEVSIM_DATA_DIR}"
    HEVSIM_TEST_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
endfunction()
