# plot tests: pure statistics/figure data (no label) and snapshot tests of the figures,
# replay and scene commands (label gl, run the voxbench binary on tests/data/small.db).
voxbench_add_test(plot_unit_tests SOURCES stats_test.cpp LIBS voxbench_plot)

voxbench_add_test(plot_gl_tests
  SOURCES figures_gl_test.cpp
  LIBS voxbench_plot voxbench_render SQLite::SQLite3
  LABELS gl)
add_dependencies(plot_gl_tests voxbench)
