# One CMake target per module. The benchmark half (core..bench) never links GL.
set(VOXBENCH_HEADLESS_MODULES core config env collision bounds planning bench)
set(VOXBENCH_RENDER_MODULES render ui plot explore)

set(modules ${VOXBENCH_HEADLESS_MODULES})
if(VOXBENCH_BUILD_RENDER)
  list(APPEND modules ${VOXBENCH_RENDER_MODULES})
endif()
foreach(module IN LISTS modules)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
add_subdirectory(app)
