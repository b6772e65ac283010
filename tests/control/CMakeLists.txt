# The ControlUnit (its robot threads, links, collision gate, force acquisition, the launcher of a set-up, the room
# from the command line), trajectory playback on the controller's clock and the console loop, against real
# aramis-simrobot processes over loopback sockets (label "control"; threaded: the ThreadSanitizer stage runs it). Every test has a
# TIMEOUT: a hang is a failure, never a stuck suite.
find_package(Threads REQUIRED)
add_executable(aramis_control_tests trajectory_player_test.cpp console_loop_test.cpp control_unit_test.cpp
                                    scene_gate_test.cpp force_acquisition_test.cpp simulated_setup_test.cpp
                                    launcher_test.cpp room_cli_test.cpp)
target_link_libraries(aramis_control_tests PRIVATE aramis_test_main Threads::Threads)
target_compile_definitions(aramis_control_tests PRIVATE ARAMIS_SIMROBOT="$<TARGET_FILE:aramis-simrobot>"
                                                        ARAMIS_CLI="$<TARGET_FILE:aramis-cli>")
add_dependencies(aramis_control_tests aramis-simrobot aramis-cli aramis-simamp aramis-forced)
aramis_warnings(aramis_control_tests)
gtest_discover_tests(aramis_control_tests DISCOVERY_MODE PRE_TEST TEST_PREFIX "control." PROPERTIES LABELS "control"
                     TIMEOUT 60)

# The knot on a foot switch, live: a learnt knot instantiated at the held tips and run on aramis-simrobot
# processes with the simulated force chain (docs/teleop.md "The knot on a foot switch").
add_executable(aramis_console_skill_tests skill_trigger_test.cpp)
target_link_libraries(aramis_console_skill_tests PRIVATE aramis_test_main Threads::Threads)
target_compile_definitions(aramis_console_skill_tests PRIVATE ARAMIS_SIMROBOT="$<TARGET_FILE:aramis-simrobot>")
add_dependencies(aramis_console_skill_tests aramis-simrobot aramis-simamp aramis-forced)
aramis_warnings(aramis_console_skill_tests)
gtest_discover_tests(aramis_console_skill_tests DISCOVERY_MODE PRE_TEST TEST_PREFIX "control." PROPERTIES LABELS
                     "control" TIMEOUT 240)
