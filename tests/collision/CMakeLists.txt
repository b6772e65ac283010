# Collision detection (docs/collision.md): OBB SAT against FCL, the set-up model, aramis-cli obb.
# FCL (libfcl-dev) is a test-only reference: linked here, never into aramis_core or aramis-cli. Its CMake
# config is used (not pkg-config, which would add -std=c++11); its headers are SYSTEM so that -Werror
# applies to our code only.
find_package(fcl REQUIRED CONFIG)

add_executable(aramis_collision_tests
  obb_test.cpp
  collision_model_test.cpp
  scene_objects_test.cpp
  obb_cli_test.cpp)
target_link_libraries(aramis_collision_tests PRIVATE aramis_test_main fcl)
target_include_directories(aramis_collision_tests SYSTEM PRIVATE ${FCL_INCLUDE_DIRS})
target_compile_definitions(aramis_collision_tests PRIVATE ARAMIS_CLI="$<TARGET_FILE:aramis-cli>")
add_dependencies(aramis_collision_tests aramis-cli)
aramis_warnings(aramis_collision_tests)
gtest_discover_tests(aramis_collision_tests DISCOVERY_MODE PRE_TEST TEST_PREFIX "collision." PROPERTIES LABELS "unit" TIMEOUT 600)

if(ARAMIS_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(aramis_collision_bench collision_bench.cpp)
  target_link_libraries(aramis_collision_bench PRIVATE aramis_test_support benchmark::benchmark fcl)
  target_include_directories(aramis_collision_bench SYSTEM PRIVATE ${FCL_INCLUDE_DIRS})
  aramis_warnings(aramis_collision_bench)
  # Smoke run in the suite; the figures in docs/collision.md come from --benchmark_repetitions=10.
  add_test(NAME bench.collision.smoke COMMAND aramis_collision_bench --benchmark_min_time=0.001)
  set_tests_properties(bench.collision.smoke PROPERTIES LABELS "bench")
endif()
