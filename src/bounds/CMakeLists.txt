# voxbench_bounds: certified lower bounds on a problem's optimal path length (docs/bounds.md). The
# grid, the octree walk and the visibility search are internals, not on the public include path.
add_library(voxbench_bounds STATIC lower_bound.cpp occupied_boxes.cpp free_grid.cpp visibility.cpp)
target_include_directories(voxbench_bounds PUBLIC ${PROJECT_SOURCE_DIR}/include
                           PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_features(voxbench_bounds PUBLIC cxx_std_20)
target_link_libraries(voxbench_bounds PUBLIC voxbench_config voxbench_env
                      PRIVATE voxbench_ompl voxbench_octomap voxbench_warnings)
