# ControlUnit trajectory playback on the controller's clock and the TrajectoryPlayer, against real aramis-simrobot
# processes over loopback sockets (label "control"; threaded: the ThreadSanitizer stage runs it). Every test has a
# TIMEOUT: a hang is a failure, never a stuck suite.
find_package(Threads REQUIRED)
add_executable(aramis_control_tests ../unit/test_main.cpp trajectory_player_test.cpp console_loop_test.cpp)
target_link_libraries(aramis_control_tests PRIVATE aramis_core GTest::gtest Threads::Threads)
target_compile_definitions(aramis_control_tests PRIVATE ARAMIS_SIMROBOT="$<TARGET_FILE:aramis-simrobot>")
add_dependencies(aramis_control_tests aramis-simrobot aramis-simamp aramis-forced)
aramis_warnings(aramis_control_tests)
gtest_discover_tests(aramis_control_tests DISCOVERY_MODE PRE_TEST TEST_PREFIX "control." PROPERTIES LABELS "control"
                     TIMEOUT 60)

# The knot on a foot switch, live: a learnt knot instantiated at the held tips and run on aramis-simrobot
# processes with the simulated force chain (docs/teleop.md "The knot on a foot switch").
add_executable(aramis_console_skill_tests ../unit/test_main.cpp skill_trigger_test.cpp)
target_link_libraries(aramis_console_skill_tests PRIVATE aramis_core GTest::gtest Threads::Threads)
target_compile_definitions(aramis_console_skill_tests PRIVATE ARAMIS_SIMROBOT="$<TARGET_FILE:aramis-simrobot>")
add_dependencies(aramis_console_skill_tests aramis-simrobot aramis-simamp aramis-forced)
aramis_warnings(aramis_console_skill_tests)
gtest_discover_tests(aramis_console_skill_tests DISCOVERY_MODE PRE_TEST TEST_PREFIX "control." PROPERTIES LABELS
                     "control" TIMEOUT 240)
