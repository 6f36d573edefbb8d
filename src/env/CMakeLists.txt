add_library(voxbench_env STATIC map.cpp leaves.cpp world.cpp elevation.cpp)
target_include_directories(voxbench_env PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_compile_features(voxbench_env PUBLIC cxx_std_20)
target_link_libraries(voxbench_env PUBLIC voxbench_core voxbench_octomap PRIVATE voxbench_warnings)
