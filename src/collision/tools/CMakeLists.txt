# voxbench_collision_tools: pose files, pose sampling and synthetic maps, for the app and the tests
# (not used by the checkers).
add_library(voxbench_collision_tools STATIC pose_file.cpp pose_sampler.cpp synthetic_map.cpp)
target_include_directories(voxbench_collision_tools PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_compile_features(voxbench_collision_tools PUBLIC cxx_std_20)
target_link_libraries(voxbench_collision_tools PUBLIC voxbench_env PRIVATE voxbench_octomap voxbench_warnings)
