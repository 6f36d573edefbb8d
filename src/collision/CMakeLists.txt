# voxbench_collision: the CollisionChecker interface, FCL's checker and the voxel checker (design:
# docs/collision.md). Its internals live in voxel/ and are not on the public include path.
add_library(voxbench_collision STATIC
  factory.cpp
  fcl_checker.cpp
  voxel_checker.cpp
  voxel/engine.cpp
  voxel/voxel_tree.cpp
  voxel/distance_field.cpp
  voxel/planar_field.cpp
  voxel/hit_map.cpp
  voxel/box_sweep.cpp
  voxel/tree_walk.cpp
  voxel/cell_columns.cpp)
target_include_directories(voxbench_collision PUBLIC ${PROJECT_SOURCE_DIR}/include
                           PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_features(voxbench_collision PUBLIC cxx_std_20)
# No fused multiply-adds where the x86-64-v3 code could use them: FCL's box-box test must round as
# FCL does (voxel/isa.hpp).
target_compile_options(voxbench_collision PRIVATE -ffp-contract=off)
target_link_libraries(voxbench_collision PUBLIC voxbench_env PRIVATE fcl voxbench_octomap voxbench_warnings)

add_subdirectory(tools)
