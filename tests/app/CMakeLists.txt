voxbench_add_test(test_cli SOURCES cli_test.cpp LIBS voxbench_octomap)
add_dependencies(test_cli voxbench)
voxbench_add_test(test_safety SOURCES safety_test.cpp LIBS voxbench_bench voxbench_octomap SQLite::SQLite3)
add_dependencies(test_safety voxbench)
