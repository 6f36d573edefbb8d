# voxbench_plot: the paper's figures (status bars, box plots, progress curves) from plain run
# records, drawn with the ImGui draw list into render frames. No OMPL, no bench.
add_library(voxbench_plot STATIC stats.cpp figure_data.cpp charts.cpp)
target_include_directories(voxbench_plot PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_compile_features(voxbench_plot PUBLIC cxx_std_20)
target_link_libraries(voxbench_plot PUBLIC voxbench_ui voxbench_render PRIVATE voxbench_warnings)
