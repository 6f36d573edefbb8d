cmake_minimum_required(VERSION 3.22)
project(voxbench VERSION 0.1.0 LANGUAGES C CXX)

# voxbench: benchmark OMPL's optimizing planners on OctoMaps, and render the results headlessly.
option(VOXBENCH_WERROR "Treat warnings as errors (CI turns this on)" OFF)
option(VOXBENCH_BUILD_TESTS "Build the GoogleTest suites" ON)
option(VOXBENCH_BUILD_RENDER "Build the OSMesa renderer, scene scripts and figures" ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# Asserts stay on in Release (programmer bugs are caught everywhere): strip -DNDEBUG.
foreach(cfg RELEASE RELWITHDEBINFO MINSIZEREL)
  string(REPLACE "-DNDEBUG" "" CMAKE_CXX_FLAGS_${cfg} "${CMAKE_CXX_FLAGS_${cfg}}")
  string(REPLACE "-DNDEBUG" "" CMAKE_C_FLAGS_${cfg} "${CMAKE_C_FLAGS_${cfg}}")
endforeach()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

# ---- third-party packages (all from Debian 12) ----
find_package(PkgConfig REQUIRED)
find_package(ompl REQUIRED)
find_package(octomap REQUIRED)
find_package(fcl REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(Threads REQUIRED)

# OMPL 1.5 exports variables, not targets: wrap them in an interface target. Its
# OMPL_LIBRARIES also names boost and ODE .so files that only their -dev packages provide; we
# link libompl alone (its own shared-library dependencies load at run time).
find_library(VOXBENCH_OMPL_LIBRARY NAMES ompl PATHS ${OMPL_LIBRARY_DIRS} REQUIRED)
add_library(voxbench_ompl INTERFACE)
target_include_directories(voxbench_ompl SYSTEM INTERFACE ${OMPL_INCLUDE_DIRS})
target_link_libraries(voxbench_ompl INTERFACE ${VOXBENCH_OMPL_LIBRARY})

add_library(voxbench_octomap INTERFACE)
target_include_directories(voxbench_octomap SYSTEM INTERFACE ${OCTOMAP_INCLUDE_DIRS})
target_link_libraries(voxbench_octomap INTERFACE ${OCTOMAP_LIBRARIES})

# Warnings for our own code only.
add_library(voxbench_warnings INTERFACE)
target_compile_options(voxbench_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                       $<$<BOOL:${VOXBENCH_WERROR}>:-Werror>)

if(VOXBENCH_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()

add_subdirectory(src)
if(VOXBENCH_BUILD_TESTS)
  add_subdirectory(tests)
endif()
