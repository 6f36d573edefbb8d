# libFuzzer targets for voxbench's readers and the explorer's message decoder, under
# AddressSanitizer and UndefinedBehaviorSanitizer.
# A project of its own (clang only): scripts/fuzz configures it into build/fuzz and runs each
# target for a bounded time on its seed corpus (corpus/<target>/).
cmake_minimum_required(VERSION 3.22)
project(voxbench_fuzz LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(octomap REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json REQUIRED)

set(root ${CMAKE_CURRENT_SOURCE_DIR}/../..)
# FUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION (the libFuzzer/OSS-Fuzz convention): readers skip what only
# guards production, e.g. reading YAML in a forked child first, so that the fuzzer sees the loop itself.
set(sanitize -DFUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g -O1)

function(voxbench_fuzz name)
  add_executable(${name} ${ARGN})
  target_include_directories(${name} PRIVATE ${root}/include ${root}/src/config)
  target_include_directories(${name} SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
  target_compile_options(${name} PRIVATE ${sanitize})
  target_link_options(${name} PRIVATE ${sanitize})
endfunction()

voxbench_fuzz(fuzz_config fuzz_config.cpp ${root}/src/config/config.cpp ${root}/src/config/yaml_reader.cpp
              ${root}/src/config/planner_names.cpp ${root}/src/config/yaml_guard.cpp)
target_link_libraries(fuzz_config PRIVATE yaml-cpp)
voxbench_fuzz(fuzz_map fuzz_map.cpp ${root}/src/env/map.cpp ${root}/src/env/leaves.cpp)
target_link_libraries(fuzz_map PRIVATE ${OCTOMAP_LIBRARIES})
voxbench_fuzz(fuzz_pose fuzz_pose.cpp ${root}/src/collision/tools/pose_file.cpp)
find_package(PkgConfig REQUIRED)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
find_package(glm REQUIRED)
voxbench_fuzz(fuzz_scene fuzz_scene.cpp ${root}/src/ui/scene_script.cpp ${root}/src/ui/widgets.cpp
              ${root}/src/render/image.cpp ${root}/src/config/yaml_guard.cpp)
target_link_libraries(fuzz_scene PRIVATE yaml-cpp PkgConfig::IMGUI PkgConfig::STB glm::glm)
voxbench_fuzz(fuzz_message fuzz_message.cpp ${root}/src/explore/protocol.cpp)
target_link_libraries(fuzz_message PRIVATE nlohmann_json::nlohmann_json)
