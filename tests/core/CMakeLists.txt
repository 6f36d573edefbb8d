voxbench_add_test(test_core SOURCES core_test.cpp counter_test.cpp huge_pages_test.cpp bounded_test.cpp LIBS voxbench_core)
