# GUI-layer tests (label "gui"): headless scene-graph tests of aramis_view, and a
# screenshot smoke test of the application (needs an X server: ctest runs inside
# xvfb-run -a, or the script starts its own).

add_executable(aramis_view_tests view_test.cpp)
target_link_libraries(aramis_view_tests PRIVATE aramis_view GTest::gtest_main)
aramis_warnings(aramis_view_tests)
gtest_discover_tests(aramis_view_tests DISCOVERY_MODE PRE_TEST PROPERTIES LABELS "gui")

find_package(Qt5 REQUIRED COMPONENTS Gui)
add_executable(aramis_screenshot_check screenshot_check.cpp)
target_link_libraries(aramis_screenshot_check PRIVATE Qt5::Gui)
aramis_warnings(aramis_screenshot_check)

# The main window's size in pixels (src/gui/main_window.cpp).
add_test(NAME gui_screenshot
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_screenshot_test.sh $<TARGET_FILE:aramis> $<TARGET_FILE:aramis_screenshot_check>
          ${CMAKE_CURRENT_BINARY_DIR}/gui_screenshot.png 1200 800)
set_tests_properties(gui_screenshot PROPERTIES LABELS "gui" TIMEOUT 60)

# Command-line contract: exit status 2 for bad arguments and set-ups that fail to load (no display needed).
add_test(NAME gui_bad_arguments COMMAND sh -c "\"$0\" --no-such-option; test $? -eq 2" $<TARGET_FILE:aramis>)
add_test(NAME gui_bad_setup COMMAND sh -c "\"$0\" --setup /nonexistent/setup.json; test $? -eq 2" $<TARGET_FILE:aramis>)
add_test(NAME gui_help COMMAND aramis --help)
set_tests_properties(gui_bad_arguments gui_bad_setup PROPERTIES LABELS "gui")
set_tests_properties(gui_help PROPERTIES LABELS "gui" PASS_REGULAR_EXPRESSION "--screenshot")
add_subdirectory(panels)
