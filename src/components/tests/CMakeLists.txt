hevsim_add_tests(components_tests SOURCES engine_test.cpp machine_test.cpp battery_test.cpp body_test.cpp LIBS hevsim_components)
