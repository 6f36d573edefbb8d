voxbench_add_test(test_env SOURCES map_test.cpp leaves_test.cpp world_test.cpp elevation_test.cpp LIBS voxbench_env voxbench_octomap)
