hevsim_add_tests(sim_run_loop_tests SOURCES run_loop_test.cpp LIBS hevsim_sim)
hevsim_add_tests(sim_drivability_tests SOURCES drivability_test.cpp LIBS hevsim_sim)
hevsim_add_tests(sim_perturbation_tests SOURCES perturbation_test.cpp LIBS hevsim_hybrid)
# GCC 12 reports a false -Wmaybe-uninitialized inside std::regex's std::function when this test
# is built at -O2 with the sanitizers (RelWithDebInfo + ASan/UBSan); the warning is the
# library's, not the test's.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set_source_files_properties(perturbation_test.cpp PROPERTIES COMPILE_OPTIONS "-Wno-maybe-uninitialized")
endif()
