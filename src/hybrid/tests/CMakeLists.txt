hevsim_add_tests(hybrid_simulation_tests SOURCES simulation_test.cpp LIBS hevsim_hybrid)
find_package(Threads REQUIRED)
hevsim_add_tests(hybrid_run_state_tests SOURCES run_state_test.cpp LIBS hevsim_hybrid Threads::Threads)
