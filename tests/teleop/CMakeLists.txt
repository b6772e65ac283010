# Teleoperation algorithms (label "teleop"): tremor cancellation, master-slave mapping, snap mode, force feedback.
add_executable(aramis_teleop_tests ../unit/test_main.cpp tremor_test.cpp mapping_test.cpp program_test.cpp session_test.cpp)
target_link_libraries(aramis_teleop_tests PRIVATE aramis_core GTest::gtest)
aramis_warnings(aramis_teleop_tests)
gtest_discover_tests(aramis_teleop_tests DISCOVERY_MODE PRE_TEST PROPERTIES LABELS "teleop")
