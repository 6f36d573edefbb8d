voxbench_add_test(test_bench SOURCES bench_test.cpp LIBS voxbench_bench voxbench_collision SQLite::SQLite3)
voxbench_add_test(test_isolation SOURCES isolation_test.cpp LIBS voxbench_bench voxbench_collision SQLite::SQLite3)
voxbench_add_test(test_parallel SOURCES parallel_test.cpp LIBS voxbench_bench voxbench_collision)
