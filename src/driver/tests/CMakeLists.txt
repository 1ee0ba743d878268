hevsim_add_tests(driver_tests SOURCES driver_test.cpp LIBS hevsim_driver)
