# GoogleTest suites, one folder per module. Tests that need a GL context carry the label `gl`.
set(VOXBENCH_TEST_DATA_DIR ${CMAKE_CURRENT_SOURCE_DIR}/data)
set(VOXBENCH_ASSETS_DIR ${PROJECT_SOURCE_DIR}/assets)

# voxbench_add_test(NAME SOURCES... LIBS... [LABELS ...]) builds one gtest binary and registers it.
function(voxbench_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main voxbench_warnings)
  target_compile_definitions(${name} PRIVATE
    VOXBENCH_TEST_DATA_DIR="${VOXBENCH_TEST_DATA_DIR}"
    VOXBENCH_ASSETS_DIR="${VOXBENCH_ASSETS_DIR}"
    VOXBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    VOXBENCH_BINARY="$<TARGET_FILE:voxbench>")
  # GL tests run once per backend: "egl.*" and "osmesa.*" tests (ctest -R '^egl\.'), with
  # VOXBENCH_GL set for the fixture and for the voxbench binary (whose --gl defaults to it).
  if(ARG_LABELS STREQUAL "gl")
    foreach(backend egl osmesa)
      gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_PREFIX "${backend}."
        PROPERTIES LABELS gl ENVIRONMENT "VOXBENCH_GL=${backend}")
    endforeach()
    return()
  endif()
  set(props "")
  if(ARG_LABELS)
    set(props PROPERTIES LABELS "${ARG_LABELS}")
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 ${props})
endfunction()

foreach(module core config env collision bounds planning bench app render ui plot explore)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    if(module MATCHES "^(render|ui|plot|explore)$" AND NOT VOXBENCH_BUILD_RENDER)
      continue()
    endif()
    add_subdirectory(${module})
  endif()
endforeach()
add_subdirectory(cluster)
