hevsim_add_tests(io_tests SOURCES toml_reader_test.cpp csv_test.cpp input_safety_test.cpp LIBS hevsim_io)
