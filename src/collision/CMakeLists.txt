add_library(voxbench_collision STATIC
  checker.cpp
  fcl_checker.cpp
  voxel_tree.cpp
  distance_field.cpp
  hit_map.cpp
  voxel_checker.cpp
  box_sweep.cpp
  tree_walk.cpp
  cell_columns.cpp
  pose_sampler.cpp
  synthetic_map.cpp
  pose_file.cpp)
target_include_directories(voxbench_collision PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_compile_features(voxbench_collision PUBLIC cxx_std_20)
# No fused multiply-adds where the x86-64-v3 code could use them: FCL's box-box test must round as
# FCL does (isa.hpp).
target_compile_options(voxbench_collision PRIVATE -ffp-contract=off)
target_link_libraries(voxbench_collision PUBLIC voxbench_env PRIVATE fcl voxbench_octomap voxbench_warnings)
