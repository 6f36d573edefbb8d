# Render tests: pure CPU tests (no label) and GL tests (label `gl`, OSMesa, headless).
voxbench_add_test(render_unit_tests
  SOURCES colormap_test.cpp camera_test.cpp voxel_mesh_test.cpp image_compare_test.cpp
          shader_log_test.cpp
  LIBS voxbench_render voxbench_env)
target_include_directories(render_unit_tests PRIVATE ${PROJECT_SOURCE_DIR}/src/render)

voxbench_add_test(render_gl_tests
  SOURCES gl_context_test.cpp golden_test.cpp
  LIBS voxbench_render voxbench_ui voxbench_env
  LABELS gl)
target_include_directories(render_gl_tests PRIVATE ${PROJECT_SOURCE_DIR}/src/render)
target_compile_definitions(render_gl_tests PRIVATE
  VOXBENCH_GOLDEN_DIR="${PROJECT_SOURCE_DIR}/tests/golden"
  VOXBENCH_GOLDEN_OUT_DIR="${CMAKE_CURRENT_BINARY_DIR}/golden-failures")

voxbench_add_test(render_cli_tests
  SOURCES cli_test.cpp
  LIBS voxbench_render
  LABELS gl)
add_dependencies(render_cli_tests voxbench)
