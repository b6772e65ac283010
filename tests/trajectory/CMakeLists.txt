# Key-frame trajectory planning (docs/trajectory.md): interpolation properties, plan files, the
# IK/speed/collision checks on the default set-up, aramis-cli keyframes.
add_executable(aramis_trajectory_tests
  keyframe_plan_test.cpp
  interpolation_test.cpp
  plan_checker_test.cpp
  keyframes_cli_test.cpp
  keyframe_store_test.cpp
  recorded_plan_test.cpp)
target_link_libraries(aramis_trajectory_tests PRIVATE aramis_test_main)
target_compile_definitions(aramis_trajectory_tests PRIVATE ARAMIS_CLI="$<TARGET_FILE:aramis-cli>")
add_dependencies(aramis_trajectory_tests aramis-cli)
aramis_warnings(aramis_trajectory_tests)
gtest_discover_tests(aramis_trajectory_tests DISCOVERY_MODE PRE_TEST TEST_PREFIX "trajectory."
                     PROPERTIES LABELS "trajectory;unit" TIMEOUT 600)

if(ARAMIS_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(aramis_trajectory_bench trajectory_bench.cpp)
  target_link_libraries(aramis_trajectory_bench PRIVATE aramis_test_support benchmark::benchmark)
  aramis_warnings(aramis_trajectory_bench)
  # Smoke run in the suite; the figures in docs/trajectory.md come from --benchmark_repetitions=10.
  add_test(NAME bench.trajectory.smoke COMMAND aramis_trajectory_bench --benchmark_min_time=0.001)
  set_tests_properties(bench.trajectory.smoke PROPERTIES LABELS "bench")
endif()
