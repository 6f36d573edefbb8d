add_library(voxbench_core STATIC progress.cpp bounded.cpp)
target_include_directories(voxbench_core PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_compile_features(voxbench_core PUBLIC cxx_std_20)
target_link_libraries(voxbench_core PRIVATE voxbench_warnings)
