# Teleoperation algorithms (label "teleop"): tremor cancellation, master-slave mapping, snap mode, force feedback.
add_executable(aramis_teleop_tests tremor_test.cpp mapping_test.cpp program_test.cpp session_test.cpp snap_session_test.cpp skill_execution_test.cpp skill_session_test.cpp virtual_contacts_test.cpp camera_follow_test.cpp)
target_link_libraries(aramis_teleop_tests PRIVATE aramis_test_main)
aramis_warnings(aramis_teleop_tests)
gtest_discover_tests(aramis_teleop_tests DISCOVERY_MODE PRE_TEST PROPERTIES LABELS "teleop")

# aramis-cli teleop on the real binary.
add_executable(aramis_teleop_cli_tests teleop_cli_test.cpp)
target_link_libraries(aramis_teleop_cli_tests PRIVATE aramis_test_main)
target_compile_definitions(aramis_teleop_cli_tests PRIVATE ARAMIS_CLI="$<TARGET_FILE:aramis-cli>")
add_dependencies(aramis_teleop_cli_tests aramis-cli)
aramis_warnings(aramis_teleop_cli_tests)
aramis_discover_tests(aramis_teleop_cli_tests "" 600 teleop cli)

# "Measure forces" through the real simulated chain (aramis-simamp -> aramis-forced -> UDP -> ControlUnit).
add_executable(aramis_teleop_force_tests force_chain_test.cpp)
target_link_libraries(aramis_teleop_force_tests PRIVATE aramis_test_main)
add_dependencies(aramis_teleop_force_tests aramis-simamp aramis-forced)
aramis_warnings(aramis_teleop_force_tests)
aramis_discover_tests(aramis_teleop_force_tests "" 60 teleop devices)
