voxbench_add_test(collision_tests
  SOURCES checker_test.cpp pose_conversion_test.cpp agreement_test.cpp pose_file_test.cpp voxel_tree_test.cpp
    distance_field_test.cpp hit_map_test.cpp rotation_test.cpp clearance_test.cpp
    streamed_build_test.cpp
  LIBS voxbench_collision voxbench_collision_tools voxbench_env)
# rotation_test.cpp checks the module's internal fast rotation (src/collision/voxel/rotation.hpp).
target_include_directories(collision_tests PRIVATE ${PROJECT_SOURCE_DIR}/src/collision)
target_link_libraries(collision_tests PRIVATE Eigen3::Eigen)
