# GUI tests of the panels (label "gui"): QTest in real windows, so they need an X server (ctest inside
# xvfb-run -a, COIN_GLXGLUE_NO_PBUFFERS=1). Each test saves a screenshot of its panel as
# panel_<name>.png in this build folder.
find_package(Qt5 REQUIRED COMPONENTS Test)
add_executable(aramis_gui_panels_tests panels_test.cpp)
target_link_libraries(aramis_gui_panels_tests PRIVATE aramis_test_support aramis_gui Qt5::Test)
set_target_properties(aramis_gui_panels_tests PROPERTIES AUTOMOC ON)
aramis_warnings(aramis_gui_panels_tests)
foreach(test keyframesAddAndPreview keyframesTooFast keyframesDragSaveLoadInsert learnFromTable learnTimeline timelinePrepareRefused timelineCrowded learnCancel
             taskByDragAndDrop taskRoundTrip onlineRun studyRun studyFigures onlineActivityKeys forceProgressionChart)
  add_test(NAME gui_panels_${test} COMMAND aramis_gui_panels_tests ${test} -platform xcb
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(gui_panels_${test} PROPERTIES LABELS "gui" TIMEOUT 180
                       ENVIRONMENT "COIN_GLXGLUE_NO_PBUFFERS=1;LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp")
endforeach()

# The online panel driving the live simulated set-up (tests/gui/panels/online_panel_test.cpp).
add_executable(aramis_gui_online_panel_tests online_panel_test.cpp)
target_link_libraries(aramis_gui_online_panel_tests PRIVATE aramis_test_support aramis_gui Qt5::Test)
set_target_properties(aramis_gui_online_panel_tests PROPERTIES AUTOMOC ON)
add_dependencies(aramis_gui_online_panel_tests aramis-simrobot aramis-simamp aramis-forced)
aramis_warnings(aramis_gui_online_panel_tests)
foreach(test onlineDrivesTheSimulatedRobots onlineRecordsEveryRobotTick onlineWithoutRobotsIsSimulationOnly)
  add_test(NAME gui_online_panel_${test} COMMAND aramis_gui_online_panel_tests ${test} -platform xcb
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(gui_online_panel_${test} PROPERTIES LABELS "gui" TIMEOUT 180
                       ENVIRONMENT "COIN_GLXGLUE_NO_PBUFFERS=1;LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp;ARAMIS_SIMROBOT=$<TARGET_FILE:aramis-simrobot>;ARAMIS_SIMAMP=$<TARGET_FILE:aramis-simamp>;ARAMIS_FORCED=$<TARGET_FILE:aramis-forced>")
endforeach()

# The devices view on hand-started controllers (tests/gui/panels/devices_panel_test.cpp, tests/support/room_support.hpp).
add_executable(aramis_gui_devices_panel_tests devices_panel_test.cpp)
target_link_libraries(aramis_gui_devices_panel_tests PRIVATE aramis_test_support aramis_gui Qt5::Test)
target_compile_definitions(aramis_gui_devices_panel_tests PRIVATE ARAMIS_SIMROBOT="$<TARGET_FILE:aramis-simrobot>")
set_target_properties(aramis_gui_devices_panel_tests PROPERTIES AUTOMOC ON)
add_dependencies(aramis_gui_devices_panel_tests aramis-simrobot aramis-simamp aramis-forced)
aramis_warnings(aramis_gui_devices_panel_tests)
foreach(test devicesConnectTheHandStartedRoom devicesMissingControllerThenSimulate)
  add_test(NAME gui_devices_panel_${test} COMMAND aramis_gui_devices_panel_tests ${test} -platform xcb
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(gui_devices_panel_${test} PROPERTIES LABELS "gui" TIMEOUT 180
                       ENVIRONMENT "COIN_GLXGLUE_NO_PBUFFERS=1;LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp;ARAMIS_SIMROBOT=$<TARGET_FILE:aramis-simrobot>;ARAMIS_SIMAMP=$<TARGET_FILE:aramis-simamp>;ARAMIS_FORCED=$<TARGET_FILE:aramis-forced>")
endforeach()

# The master pad: hand-driven masters and on-screen pedals (tests/gui/panels/master_pad_test.cpp).
add_executable(aramis_gui_master_pad_tests master_pad_test.cpp)
target_link_libraries(aramis_gui_master_pad_tests PRIVATE aramis_test_support aramis_gui Qt5::Test)
set_target_properties(aramis_gui_master_pad_tests PROPERTIES AUTOMOC ON)
aramis_warnings(aramis_gui_master_pad_tests)
foreach(test padDragMovesTheStylusInThePadPlane padWheelAndKeysMoveInDepth padSpaceHoldsTheStylusButton
             padTabSwitchesTheActiveMaster padPedalKeysPressAndReleaseTheirPedals padPedalButtonsPressAndShowTheirPedals
             padEmergencyStopButtonAndCtrlSpaceCallBack padCentreReturnsTheActiveStylus)
  add_test(NAME gui_master_pad_${test} COMMAND aramis_gui_master_pad_tests ${test} -platform xcb
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  # Real pointer events through the window system: alone on the display, so that no other test's window takes them.
  set_tests_properties(gui_master_pad_${test} PROPERTIES LABELS "gui" TIMEOUT 60 RUN_SERIAL TRUE
                       ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp")
endforeach()

# The live console operated by hand on the master pad (tests/gui/panels/live_console_test.cpp).
add_executable(aramis_gui_live_console_tests live_console_test.cpp)
target_link_libraries(aramis_gui_live_console_tests PRIVATE aramis_test_support aramis_gui Qt5::Test GTest::gtest)
set_target_properties(aramis_gui_live_console_tests PROPERTIES AUTOMOC ON)
add_dependencies(aramis_gui_live_console_tests aramis-simrobot aramis-simamp aramis-forced)
aramis_warnings(aramis_gui_live_console_tests)
foreach(test liveCycleByMouseAndKeys knotOnTheSkillPedal)
  add_test(NAME gui_live_console_${test} COMMAND aramis_gui_live_console_tests ${test} -platform xcb
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(gui_live_console_${test} PROPERTIES LABELS "gui" TIMEOUT 180 RUN_SERIAL TRUE
                       ENVIRONMENT "COIN_GLXGLUE_NO_PBUFFERS=1;LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp;ARAMIS_SIMROBOT=$<TARGET_FILE:aramis-simrobot>;ARAMIS_SIMAMP=$<TARGET_FILE:aramis-simamp>;ARAMIS_FORCED=$<TARGET_FILE:aramis-forced>")
endforeach()
