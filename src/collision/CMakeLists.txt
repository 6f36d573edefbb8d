add_library(voxbench_collision STATIC
  checker.cpp
  fcl_checker.cpp
  voxel_tree.cpp
  distance_field.cpp
  hit_map.cpp
  voxel_checker.cpp
  box_sweep.cpp
  tree_walk.cpp
  pose_sampler.cpp
  synthetic_map.cpp
  pose_file.cpp)
target_include_directories(voxbench_collision PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_compile_features(voxbench_collision PUBLIC cxx_std_20)
target_link_libraries(voxbench_collision PUBLIC voxbench_env PRIVATE fcl voxbench_octomap voxbench_warnings)
