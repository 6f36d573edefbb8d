# ui tests without a GL context: the widget registry and scene scripts.
voxbench_add_test(ui_script_tests SOURCES script_test.cpp LIBS voxbench_ui)
