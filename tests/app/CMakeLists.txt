voxbench_add_test(test_cli SOURCES cli_test.cpp LIBS voxbench_octomap)
add_dependencies(test_cli voxbench)
voxbench_add_test(test_world_cli SOURCES world_cli_test.cpp LIBS voxbench_octomap)
add_dependencies(test_world_cli voxbench)

# The README against the binary's --help and the config's keys (no GL; fast).
voxbench_add_test(test_readme SOURCES readme_test.cpp LIBS voxbench_config)
add_dependencies(test_readme voxbench)
if(TARGET voxbench_render)
  target_compile_definitions(test_readme PRIVATE VOXBENCH_WITH_RENDER)
endif()

# scripts/bench-report against the real `bench collision` (400 poses) and a fake binary.
voxbench_add_test(test_bench_report SOURCES bench_report_test.cpp LIBS voxbench_octomap)
add_dependencies(test_bench_report voxbench)
