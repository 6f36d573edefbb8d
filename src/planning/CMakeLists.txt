add_library(voxbench_planning STATIC space.cpp validity.cpp planners.cpp metrics.cpp terrain.cpp)
target_include_directories(voxbench_planning PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_compile_features(voxbench_planning PUBLIC cxx_std_20)
target_link_libraries(voxbench_planning PUBLIC voxbench_collision voxbench_config voxbench_ompl
                      PRIVATE voxbench_warnings)
