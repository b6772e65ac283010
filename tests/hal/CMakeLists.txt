# HAL, simulated controller and ControlUnit over real loopback sockets (label "hal"). Every test has a
# TIMEOUT: a hang is a failure, never a stuck suite.
find_package(Threads REQUIRED)
add_executable(aramis_hal_tests
  ../unit/test_main.cpp
  wire_format_test.cpp
  sim_client_test.cpp
  link_test.cpp
  control_unit_test.cpp
  scene_gate_test.cpp
  force_acquisition_test.cpp
  simulated_setup_test.cpp
  launcher_test.cpp
  room_cli_test.cpp
  evdev_pedals_test.cpp
  v4l2_camera_test.cpp
  hand_stylus_test.cpp
  space_navigator_test.cpp
  cli_robot_test.cpp)
target_link_libraries(aramis_hal_tests PRIVATE aramis_core GTest::gtest Threads::Threads)
# The wire-format units are private to src/hal.
target_include_directories(aramis_hal_tests PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_compile_definitions(aramis_hal_tests PRIVATE ARAMIS_SIMROBOT="$<TARGET_FILE:aramis-simrobot>"
                                                    ARAMIS_CLI="$<TARGET_FILE:aramis-cli>")
add_dependencies(aramis_hal_tests aramis-simrobot aramis-cli aramis-simamp aramis-forced)
aramis_warnings(aramis_hal_tests)
gtest_discover_tests(aramis_hal_tests DISCOVERY_MODE PRE_TEST TEST_PREFIX "hal." PROPERTIES LABELS "hal" TIMEOUT 60)
