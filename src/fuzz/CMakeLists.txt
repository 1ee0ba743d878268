# libFuzzer targets (clang only: -DHEVSIM_FUZZ=ON with CMAKE_CXX_COMPILER=clang++). Every
# library is then built with -fsanitize=fuzzer-no-link,address,undefined (cmake/warnings.cmake);
# scripts/fuzz.sh runs each target for a bounded time, seeded from data/.
foreach(target toml csv cycle sweep)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
endforeach()
target_link_libraries(fuzz_toml PRIVATE hevsim_io hevsim_warnings)
target_link_libraries(fuzz_csv PRIVATE hevsim_io hevsim_warnings)
target_link_libraries(fuzz_cycle PRIVATE hevsim_cycle hevsim_warnings)
target_link_libraries(fuzz_sweep PRIVATE hevsim_scenarios hevsim_warnings)
