add_executable(voxbench main.cpp cmd_info.cpp)
target_link_libraries(voxbench PRIVATE voxbench_env CLI11::CLI11 voxbench_warnings)
