# HAL: wire formats, links and devices, the simulated controller, over real loopback sockets (label "hal"). The
# ControlUnit on top of them is tested in tests/control. Every test has a
# TIMEOUT: a hang is a failure, never a stuck suite.
find_package(Threads REQUIRED)
add_executable(aramis_hal_tests
  wire_format_test.cpp
  sim_client_test.cpp
  link_test.cpp
  evdev_pedals_test.cpp
  v4l2_camera_test.cpp
  hand_stylus_test.cpp
  space_navigator_test.cpp
  cli_robot_test.cpp)
target_link_libraries(aramis_hal_tests PRIVATE aramis_test_main Threads::Threads)
target_compile_definitions(aramis_hal_tests PRIVATE ARAMIS_SIMROBOT="$<TARGET_FILE:aramis-simrobot>"
                                                    ARAMIS_CLI="$<TARGET_FILE:aramis-cli>")
add_dependencies(aramis_hal_tests aramis-simrobot aramis-cli aramis-simamp aramis-forced)
aramis_warnings(aramis_hal_tests)
gtest_discover_tests(aramis_hal_tests DISCOVERY_MODE PRE_TEST TEST_PREFIX "hal." PROPERTIES LABELS "hal" TIMEOUT 60)
