# voxbench_explore: the interactive explorer served to a browser (HTTP + WebSocket on one port,
# Boost.Beast), frames rendered on one GL thread and sent as JPEG (libturbojpeg). Reads plain
# records only: never links bench or OMPL.
find_package(Boost 1.74 REQUIRED)
pkg_check_modules(TURBOJPEG REQUIRED IMPORTED_TARGET libturbojpeg)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)

set(asset_dir ${CMAKE_CURRENT_SOURCE_DIR}/assets)
set(embedded ${CMAKE_CURRENT_BINARY_DIR}/assets_embedded.cpp)
add_custom_command(
  OUTPUT ${embedded}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${embedded} -DASSET_DIR=${asset_dir} -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_assets.cmake
  DEPENDS ${asset_dir}/index.html ${asset_dir}/explore.js ${CMAKE_CURRENT_SOURCE_DIR}/embed_assets.cmake
          ${PROJECT_SOURCE_DIR}/cmake/embed_text.cmake
  COMMENT "Embedding the explorer's page"
  VERBATIM)

add_library(voxbench_explore STATIC protocol.cpp scene_export.cpp panels.cpp frame_loop.cpp server.cpp window.cpp
            ${embedded})
target_include_directories(voxbench_explore PUBLIC ${PROJECT_SOURCE_DIR}/include PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(voxbench_explore SYSTEM PRIVATE ${Boost_INCLUDE_DIRS})
target_compile_features(voxbench_explore PUBLIC cxx_std_20)
# PUBLIC: every translation unit that includes Beast (the app's bench client too) must agree.
target_compile_definitions(voxbench_explore PUBLIC BOOST_BEAST_USE_STD_STRING_VIEW BOOST_ASIO_NO_DEPRECATED)
target_link_libraries(voxbench_explore
  PUBLIC voxbench_ui voxbench_render voxbench_plot voxbench_octomap
  PRIVATE PkgConfig::TURBOJPEG PkgConfig::STB nlohmann_json::nlohmann_json Threads::Threads voxbench_warnings)
# The desktop window (explore --window): GLFW, where libglfw3-dev is installed (scripts/setup).
pkg_check_modules(GLFW IMPORTED_TARGET glfw3)
if(GLFW_FOUND)
  target_link_libraries(voxbench_explore PRIVATE PkgConfig::GLFW)
  target_compile_definitions(voxbench_explore PRIVATE VOXBENCH_WITH_GLFW)
else()
  message(STATUS "glfw3 not found: voxbench explore has no --window")
endif()
