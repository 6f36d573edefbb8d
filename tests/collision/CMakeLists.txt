voxbench_add_test(collision_tests
  SOURCES checker_test.cpp pose_conversion_test.cpp agreement_test.cpp pose_file_test.cpp voxel_tree_test.cpp
    distance_field_test.cpp hit_map_test.cpp
  LIBS voxbench_collision voxbench_env)
