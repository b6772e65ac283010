# Skill transfer I (issue 8, docs/skill.md): task patterns, events, decomposition, features,
# the acceptance run on synthesized demonstrations, aramis-cli skill and the knowledge base.
add_executable(aramis_skill_tests
  ../unit/test_main.cpp
  skill_task_test.cpp
  skill_events_test.cpp
  skill_acceptance_test.cpp
  skill_cli_test.cpp)
target_link_libraries(aramis_skill_tests PRIVATE aramis_core GTest::gtest)
target_compile_definitions(aramis_skill_tests PRIVATE ARAMIS_CLI="$<TARGET_FILE:aramis-cli>"
                                                      ARAMIS_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
add_dependencies(aramis_skill_tests aramis-cli)
aramis_warnings(aramis_skill_tests)
gtest_discover_tests(aramis_skill_tests DISCOVERY_MODE PRE_TEST TEST_PREFIX "skill." PROPERTIES LABELS "skill" TIMEOUT 600)

if(ARAMIS_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(aramis_skill_bench skill_bench.cpp)
  target_link_libraries(aramis_skill_bench PRIVATE aramis_core benchmark::benchmark)
  aramis_warnings(aramis_skill_bench)
  add_test(NAME bench.skill.smoke COMMAND aramis_skill_bench --benchmark_min_time=0.001)
  set_tests_properties(bench.skill.smoke PROPERTIES LABELS "bench")
endif()
