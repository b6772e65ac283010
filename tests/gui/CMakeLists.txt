# GUI-layer tests (label "gui"): headless scene-graph tests of aramis_view, QTest tests of the application's
# windows over the live simulated set-up and the offline model (aramis_gui_tests), the start-up time and a
# screenshot smoke test of the real binary. They need an X server: ctest runs inside xvfb-run -a (with
# COIN_GLXGLUE_NO_PBUFFERS=1), or the scripts start their own.

add_executable(aramis_view_tests view_test.cpp)
target_link_libraries(aramis_view_tests PRIVATE aramis_test_support aramis_view GTest::gtest_main)
aramis_warnings(aramis_view_tests)
gtest_discover_tests(aramis_view_tests DISCOVERY_MODE PRE_TEST PROPERTIES LABELS "gui")

find_package(Qt5 REQUIRED COMPONENTS Gui Test)
add_executable(aramis_screenshot_check screenshot_check.cpp)
target_link_libraries(aramis_screenshot_check PRIVATE aramis_test_support Qt5::Gui)
aramis_warnings(aramis_screenshot_check)

# The main window's size in pixels (src/gui/main_window.cpp).
add_test(NAME gui_screenshot
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_screenshot_test.sh $<TARGET_FILE:aramis> $<TARGET_FILE:aramis_screenshot_check>
          ${CMAKE_CURRENT_BINARY_DIR}/gui_screenshot.png 1200 800)
set_tests_properties(gui_screenshot PROPERTIES LABELS "gui" TIMEOUT 60)

# The endoscope's view (EndoscopeView::kDefaultWidth x kDefaultHeight, src/gui/endoscope_view.hpp), mono and the
# stereo pair side by side in one picture of the same size; the main window's screenshot contract is unchanged.
add_test(NAME gui_endoscope_screenshot
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_endoscope_screenshot_test.sh $<TARGET_FILE:aramis>
          $<TARGET_FILE:aramis_screenshot_check> endoscope ${CMAKE_CURRENT_BINARY_DIR}/gui_endoscope_screenshot.png 1024 576)
add_test(NAME gui_endoscope_stereo_screenshot
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_endoscope_screenshot_test.sh $<TARGET_FILE:aramis>
          $<TARGET_FILE:aramis_screenshot_check> endoscope-stereo
          ${CMAKE_CURRENT_BINARY_DIR}/gui_endoscope_stereo_screenshot.png 1024 576)
add_test(NAME gui_endoscope_bad_view COMMAND sh -c "\"$0\" --view endoscopy; test $? -eq 2" $<TARGET_FILE:aramis>)
set_tests_properties(gui_endoscope_screenshot gui_endoscope_stereo_screenshot PROPERTIES LABELS "gui" TIMEOUT 60
  ENVIRONMENT "COIN_GLXGLUE_NO_PBUFFERS=1")
set_tests_properties(gui_endoscope_bad_view PROPERTIES LABELS "gui")
# --console-bench is a benchmark run by hand (docs/teleop.md "Latency with the GUI"): not in the suite, because it
# hangs now and then inside Mesa llvmpipe's buffer swap under Xvfb (3 of 12 runs here). Its argument check is.
add_test(NAME gui_console_bench_needs_a_view COMMAND sh -c "\"$0\" --console-bench 2; test $? -eq 2" $<TARGET_FILE:aramis>)
set_tests_properties(gui_console_bench_needs_a_view PROPERTIES LABELS "gui")

# Command-line contract: exit status 2 for bad arguments and set-ups that fail to load (no display needed).
add_test(NAME gui_bad_arguments COMMAND sh -c "\"$0\" --no-such-option; test $? -eq 2" $<TARGET_FILE:aramis>)
add_test(NAME gui_bad_setup COMMAND sh -c "\"$0\" --setup /nonexistent/setup.json; test $? -eq 2" $<TARGET_FILE:aramis>)
add_test(NAME gui_help COMMAND aramis --help)
set_tests_properties(gui_bad_arguments gui_bad_setup PROPERTIES LABELS "gui")
set_tests_properties(gui_help PROPERTIES LABELS "gui" PASS_REGULAR_EXPRESSION "--screenshot")

# QTest-driven tests of the application's windows (real windows: ctest runs inside xvfb-run -a). The
# screenshots they keep land in this build folder (gui_*.png).
add_executable(aramis_gui_tests gui_test.cpp)
target_link_libraries(aramis_gui_tests PRIVATE aramis_test_support aramis_gui Qt5::Test GTest::gtest)
target_compile_definitions(aramis_gui_tests PRIVATE ARAMIS_GUI_ARTIFACTS="${CMAKE_CURRENT_BINARY_DIR}")
add_dependencies(aramis_gui_tests aramis-simrobot)
aramis_warnings(aramis_gui_tests)
gtest_discover_tests(aramis_gui_tests DISCOVERY_MODE PRE_TEST
  PROPERTIES LABELS "gui" TIMEOUT 120 ENVIRONMENT "COIN_GLXGLUE_NO_PBUFFERS=1")

# Start-up time through the real binary, live simulated set-up (figures in gui_startup.json).
add_test(NAME gui_startup
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_startup_test.sh $<TARGET_FILE:aramis> ${CMAKE_CURRENT_BINARY_DIR}/gui_startup.json)
set_tests_properties(gui_startup PROPERTIES LABELS "gui" TIMEOUT 60 ENVIRONMENT "COIN_GLXGLUE_NO_PBUFFERS=1")

# --stereo: a mode the display has (anaglyph) starts and writes its picture; an unknown mode is a usage error.
add_test(NAME gui_stereo_option
  COMMAND $<TARGET_FILE:aramis> --offline --stereo anaglyph --screenshot ${CMAKE_CURRENT_BINARY_DIR}/gui_stereo_option.png
          --quit-after 0.5)
add_test(NAME gui_stereo_bad_mode COMMAND sh -c "\"$0\" --stereo 3d; test $? -eq 2" $<TARGET_FILE:aramis>)
set_tests_properties(gui_stereo_option PROPERTIES LABELS "gui" TIMEOUT 60 ENVIRONMENT "COIN_GLXGLUE_NO_PBUFFERS=1")
set_tests_properties(gui_stereo_bad_mode PROPERTIES LABELS "gui")
add_subdirectory(panels)

# Applying a learned skill with its preview (SkillApplyPanel) in a real main window; learns a synthesized knot
# demonstration first (tests/support/apply_support.hpp). Screenshots gui_skill_apply_*.png.
add_executable(aramis_gui_skill_apply_tests skill_apply_test.cpp)
target_link_libraries(aramis_gui_skill_apply_tests PRIVATE aramis_test_support aramis_gui Qt5::Test GTest::gtest)
target_compile_definitions(aramis_gui_skill_apply_tests PRIVATE ARAMIS_GUI_ARTIFACTS="${CMAKE_CURRENT_BINARY_DIR}")
aramis_warnings(aramis_gui_skill_apply_tests)
gtest_discover_tests(aramis_gui_skill_apply_tests DISCOVERY_MODE PRE_TEST
  PROPERTIES LABELS "gui" TIMEOUT 300 ENVIRONMENT "COIN_GLXGLUE_NO_PBUFFERS=1")

# The scene browser's objects as collision obstacles (pose editor, object boxes, collision-box view, key-frame
# check) in a real main window.
add_executable(aramis_gui_scene_objects_tests scene_objects_test.cpp)
target_link_libraries(aramis_gui_scene_objects_tests PRIVATE aramis_test_support aramis_gui Qt5::Test GTest::gtest)
aramis_warnings(aramis_gui_scene_objects_tests)
gtest_discover_tests(aramis_gui_scene_objects_tests DISCOVERY_MODE PRE_TEST
  PROPERTIES LABELS "gui" TIMEOUT 120 ENVIRONMENT "COIN_GLXGLUE_NO_PBUFFERS=1")

# The endoscope's view (src/gui/endoscope_view.hpp) in a real main window: instruments where the camera model puts
# their tips, stereo disparity, the console overlay, modes, full screen; a real endoscope's video from synthetic optics
# (endoscope_video_test.cpp). Screenshots gui_endoscope_*.png.
add_executable(aramis_gui_endoscope_tests endoscope_view_test.cpp endoscope_video_test.cpp)
target_link_libraries(aramis_gui_endoscope_tests PRIVATE aramis_test_support aramis_gui Qt5::Test GTest::gtest)
target_compile_definitions(aramis_gui_endoscope_tests PRIVATE ARAMIS_GUI_ARTIFACTS="${CMAKE_CURRENT_BINARY_DIR}")
aramis_warnings(aramis_gui_endoscope_tests)
gtest_discover_tests(aramis_gui_endoscope_tests DISCOVERY_MODE PRE_TEST
  PROPERTIES LABELS "gui" TIMEOUT 120 ENVIRONMENT "COIN_GLXGLUE_NO_PBUFFERS=1")
