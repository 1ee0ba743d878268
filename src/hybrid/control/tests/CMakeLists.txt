# The control modules are tested on the reference vehicle's own figures (built by the
# simulation library), so that the checks follow the data.
hevsim_add_tests(control_tests SOURCES control_test.cpp strategy_parts_test.cpp ecms_test.cpp LIBS hevsim_hybrid_control hevsim_hybrid)
