hevsim_add_tests(optimal_tests SOURCES dp_test.cpp LIBS hevsim_optimal)
