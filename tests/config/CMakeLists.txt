voxbench_add_test(test_config SOURCES config_test.cpp LIBS voxbench_config)
