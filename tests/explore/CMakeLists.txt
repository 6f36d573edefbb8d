# explore tests: the protocol and scene export (no GL), the server over loopback (python, its own
# server started and stopped by pid), and a real browser (label `browser`: Chromium + Selenium).
voxbench_add_test(explore_unit_tests SOURCES explore_test.cpp LIBS voxbench_explore voxbench_ui)

find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME explore.protocol
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/protocol_test.py $<TARGET_FILE:voxbench>
          ${VOXBENCH_TEST_DATA_DIR}/small.db)
set_tests_properties(explore.protocol PROPERTIES LABELS "gl;explore" TIMEOUT 300)

foreach(backend egl osmesa)
  add_test(NAME ${backend}.explore.browser
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/browser_test.py $<TARGET_FILE:voxbench>
            ${VOXBENCH_TEST_DATA_DIR}/small.db ${CMAKE_CURRENT_BINARY_DIR}/browser-${backend})
  set_tests_properties(${backend}.explore.browser PROPERTIES LABELS "gl;browser" TIMEOUT 400
    ENVIRONMENT "VOXBENCH_GL=${backend}")
endforeach()

# The desktop window (label `window`): voxbench explore --window on an Xvfb display the test
# starts and stops by pid, driven by xdotool, looked at with xwd.
if(GLFW_FOUND)
  foreach(backend egl osmesa)
    add_test(NAME ${backend}.explore.window
      COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/window_test.py $<TARGET_FILE:voxbench>
              ${VOXBENCH_TEST_DATA_DIR}/small.db ${CMAKE_CURRENT_BINARY_DIR}/window-${backend})
    set_tests_properties(${backend}.explore.window PROPERTIES LABELS "gl;window" TIMEOUT 300
      ENVIRONMENT "VOXBENCH_GL=${backend}")
  endforeach()
endif()
