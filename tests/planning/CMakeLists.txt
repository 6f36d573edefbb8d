voxbench_add_test(test_planning SOURCES planning_test.cpp terrain_test.cpp LIBS voxbench_bench voxbench_planning voxbench_ompl)
voxbench_add_test(test_motion_validator SOURCES motion_validator_test.cpp LIBS voxbench_planning voxbench_collision voxbench_ompl)
voxbench_add_test(test_nearest_neighbors SOURCES nearest_neighbors_test.cpp
  LIBS voxbench_bench voxbench_planning voxbench_collision voxbench_ompl)
# nearest_neighbors_test.cpp checks the module's internal structure (src/planning/nearest/).
target_include_directories(test_nearest_neighbors PRIVATE ${PROJECT_SOURCE_DIR}/src/planning)
