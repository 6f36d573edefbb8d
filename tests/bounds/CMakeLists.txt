voxbench_add_test(bounds_tests SOURCES lower_bound_test.cpp
  LIBS voxbench_bounds voxbench_collision voxbench_env voxbench_octomap)
# The tests check the module's internals (the grid, the octree walk, line of sight) too.
target_include_directories(bounds_tests PRIVATE ${PROJECT_SOURCE_DIR}/src/bounds ${PROJECT_SOURCE_DIR}/tests)
