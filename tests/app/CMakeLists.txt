voxbench_add_test(test_cli SOURCES cli_test.cpp LIBS voxbench_octomap)
add_dependencies(test_cli voxbench)
voxbench_add_test(test_world_cli SOURCES world_cli_test.cpp LIBS voxbench_octomap)
add_dependencies(test_world_cli voxbench)
