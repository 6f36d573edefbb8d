# voxbench_render: headless OpenGL (EGL or OSMesa) rendering of maps, robot boxes and paths to PNG.
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(EGL REQUIRED IMPORTED_TARGET egl)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
find_package(glm REQUIRED)

# Shaders are real files in shaders/, embedded at build time as C++ string constants.
set(VOXBENCH_SHADERS
  voxel.vert voxel.frag
  box.vert box.frag
  line.vert line.geom line.frag
  imgui.vert imgui.frag)
set(shader_dir ${PROJECT_SOURCE_DIR}/shaders)
set(shader_files "")
foreach(s IN LISTS VOXBENCH_SHADERS)
  list(APPEND shader_files ${shader_dir}/${s})
endforeach()
set(embedded ${CMAKE_CURRENT_BINARY_DIR}/shaders_embedded.cpp)
string(REPLACE ";" "," shader_list "${VOXBENCH_SHADERS}")
add_custom_command(
  OUTPUT ${embedded}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${embedded} -DSHADER_DIR=${shader_dir} "-DSHADERS=${shader_list}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_shaders.cmake
  DEPENDS ${shader_files} ${CMAKE_CURRENT_SOURCE_DIR}/embed_shaders.cmake ${PROJECT_SOURCE_DIR}/cmake/embed_text.cmake
  COMMENT "Embedding GLSL shaders"
  VERBATIM)

add_library(voxbench_render STATIC
  camera.cpp
  color.cpp
  context.cpp
  egl_context.cpp
  gl_api.cpp
  image.cpp
  map_drawing.cpp
  osmesa_context.cpp
  overlay_drawing.cpp
  renderer.cpp
  scene.cpp
  shader_program.cpp
  voxel_mesh.cpp
  ${embedded})
target_include_directories(voxbench_render PUBLIC ${PROJECT_SOURCE_DIR}/include
                           PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# Third-party headers are SYSTEM so our warning flags do not apply to them.
get_target_property(_glm_inc glm::glm INTERFACE_INCLUDE_DIRECTORIES)
target_include_directories(voxbench_render SYSTEM PUBLIC ${IMGUI_INCLUDE_DIRS} ${_glm_inc}
                           PRIVATE ${OSMESA_INCLUDE_DIRS} ${STB_INCLUDE_DIRS})
target_compile_features(voxbench_render PUBLIC cxx_std_20)
target_link_libraries(voxbench_render
  PUBLIC voxbench_core voxbench_octomap glm::glm PkgConfig::IMGUI
  PRIVATE PkgConfig::OSMESA PkgConfig::EGL PkgConfig::STB Threads::Threads voxbench_warnings)
