add_library(voxbench_config STATIC planner_names.cpp config.cpp yaml_reader.cpp yaml_guard.cpp)
target_include_directories(voxbench_config PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_compile_features(voxbench_config PUBLIC cxx_std_20)
target_link_libraries(voxbench_config PUBLIC voxbench_core PRIVATE yaml-cpp voxbench_warnings)
