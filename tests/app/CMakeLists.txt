voxbench_add_test(test_cli SOURCES cli_test.cpp LIBS voxbench_octomap)
add_dependencies(test_cli voxbench)
