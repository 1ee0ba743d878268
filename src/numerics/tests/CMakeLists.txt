hevsim_add_tests(numerics_tests SOURCES table_test.cpp LIBS hevsim_numerics)
