# Key-frame trajectory planning (issue 7, docs/trajectory.md): interpolation properties, plan files, the
# IK/speed/collision checks on the default set-up, aramis-cli keyframes.
add_executable(aramis_trajectory_tests
  ../unit/test_main.cpp
  keyframe_plan_test.cpp
  interpolation_test.cpp
  plan_checker_test.cpp
  keyframes_cli_test.cpp)
target_link_libraries(aramis_trajectory_tests PRIVATE aramis_core GTest::gtest)
target_compile_definitions(aramis_trajectory_tests PRIVATE ARAMIS_CLI="$<TARGET_FILE:aramis-cli>")
add_dependencies(aramis_trajectory_tests aramis-cli)
aramis_warnings(aramis_trajectory_tests)
gtest_discover_tests(aramis_trajectory_tests DISCOVERY_MODE PRE_TEST TEST_PREFIX "trajectory."
                     PROPERTIES LABELS "trajectory;unit" TIMEOUT 600)
