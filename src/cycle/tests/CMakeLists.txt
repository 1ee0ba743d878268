hevsim_add_tests(cycle_tests SOURCES drive_cycle_test.cpp LIBS hevsim_cycle)
