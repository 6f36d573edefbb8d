# voxbench_ui: Dear ImGui panels over render frames (title, legend, metrics table), the widget
# registry, the explorer (scene from widgets) and the scene-script interpreter.
add_library(voxbench_ui STATIC overlay.cpp widgets.cpp explorer.cpp scene_script.cpp)
target_include_directories(voxbench_ui PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_compile_features(voxbench_ui PUBLIC cxx_std_20)
target_link_libraries(voxbench_ui PUBLIC voxbench_render PRIVATE voxbench_config yaml-cpp voxbench_warnings)
