add_executable(voxbench main.cpp cmd_info.cpp cmd_run.cpp cmd_export.cpp
  cmd_collide.cpp cmd_bench_collision.cpp cmd_bench_planning.cpp cmd_bench_motion.cpp cmd_rerun.cpp
  cmd_bench_isolation.cpp cmd_world.cpp cmd_merge.cpp cmd_bench_jobs.cpp
  cmd_bench_bounds.cpp cmd_bench_ground_truth.cpp cmd_bench_neighbors.cpp planning_world.cpp)
target_link_libraries(voxbench PRIVATE voxbench_bench voxbench_collision voxbench_collision_tools voxbench_env CLI11::CLI11 voxbench_warnings)
if(TARGET voxbench_render)
  target_sources(voxbench PRIVATE cmd_render.cpp cmd_bench_render.cpp cmd_scene.cpp cmd_replay.cpp cmd_figures.cpp
                 trial_source.cpp cmd_explore.cpp cmd_bench_explore.cpp)
  target_link_libraries(voxbench PRIVATE voxbench_render voxbench_ui voxbench_plot voxbench_explore)
  find_package(Boost 1.74 REQUIRED)
  target_include_directories(voxbench SYSTEM PRIVATE ${Boost_INCLUDE_DIRS})
  target_link_libraries(voxbench PRIVATE nlohmann_json::nlohmann_json)
  target_compile_definitions(voxbench PRIVATE VOXBENCH_WITH_RENDER)
endif()
