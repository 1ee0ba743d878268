hevsim_add_tests(sim_tests SOURCES simulation_test.cpp LIBS hevsim_sim)
