# Skill transfer I (docs/skill.md): task patterns, events, decomposition, features,
# the acceptance run on synthesized demonstrations, aramis-cli skill and the knowledge base; the
# synthesizer's widened space and the sweep of the learning over it, the independent sample and
# the JIGSAWS knot-tying trials (tests/data/jigsaws) through the real CLI.
add_executable(aramis_skill_tests
  skill_task_test.cpp
  skill_events_test.cpp
  skill_acceptance_test.cpp
  skill_cli_test.cpp
  skill_sample_test.cpp
  skill_synth_test.cpp
  skill_sweep_test.cpp
  skill_jigsaws_test.cpp)
target_link_libraries(aramis_skill_tests PRIVATE aramis_test_main)
target_compile_definitions(aramis_skill_tests PRIVATE ARAMIS_CLI="$<TARGET_FILE:aramis-cli>"
                                                      ARAMIS_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data"
                                                      ARAMIS_KNOT_SAMPLE_DIR="${CMAKE_CURRENT_BINARY_DIR}/knot-demos-sample")
add_dependencies(aramis_skill_tests aramis-cli)
aramis_warnings(aramis_skill_tests)
gtest_discover_tests(aramis_skill_tests DISCOVERY_MODE PRE_TEST TEST_PREFIX "skill." PROPERTIES LABELS "skill" TIMEOUT 600)

# Skill transfer II (docs/skill.md "Instantiation"): skill::Instantiator and aramis-cli skill apply.
add_executable(aramis_skill_apply_tests apply_test.cpp apply_route_test.cpp apply_cli_test.cpp
  evaluation_test.cpp)
target_link_libraries(aramis_skill_apply_tests PRIVATE aramis_test_main)
target_compile_definitions(aramis_skill_apply_tests PRIVATE ARAMIS_CLI="$<TARGET_FILE:aramis-cli>"
                                                            ARAMIS_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
add_dependencies(aramis_skill_apply_tests aramis-cli aramis-simrobot)  # ExecutesTheInstantiatedKnotOnTheRobots
aramis_warnings(aramis_skill_apply_tests)
gtest_discover_tests(aramis_skill_apply_tests DISCOVERY_MODE PRE_TEST TEST_PREFIX "skill." PROPERTIES LABELS "skill" TIMEOUT 600)
# Both virtual-obstacle back ends through aramis-cli skill apply (tests/skill/apply_backend_test.cpp).
add_executable(aramis_skill_backend_tests apply_backend_test.cpp)
target_link_libraries(aramis_skill_backend_tests PRIVATE aramis_test_main)
target_compile_definitions(aramis_skill_backend_tests PRIVATE ARAMIS_CLI="$<TARGET_FILE:aramis-cli>")
add_dependencies(aramis_skill_backend_tests aramis-cli)
aramis_warnings(aramis_skill_backend_tests)
aramis_discover_tests(aramis_skill_backend_tests "skill." 600 skill osmesa)
# The 30-scene acceptance run (about a minute on the shared 2-core machine): label slow.
add_executable(aramis_skill_apply_slow_tests apply_acceptance_test.cpp apply_vobs_diagnostic_test.cpp
  apply_fluid_diagnostic_test.cpp apply_scene_diagnostic_test.cpp)
target_link_libraries(aramis_skill_apply_slow_tests PRIVATE aramis_test_main)
aramis_warnings(aramis_skill_apply_slow_tests)
aramis_discover_tests(aramis_skill_apply_slow_tests "skill." 1200 skill slow)

if(ARAMIS_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(aramis_skill_bench skill_bench.cpp)
  target_link_libraries(aramis_skill_bench PRIVATE aramis_test_support benchmark::benchmark)
  aramis_warnings(aramis_skill_bench)
  add_test(NAME bench.skill.smoke COMMAND aramis_skill_bench --benchmark_min_time=0.001)
  set_tests_properties(bench.skill.smoke PROPERTIES LABELS "bench")
  add_executable(aramis_apply_bench apply_bench.cpp)
  target_link_libraries(aramis_apply_bench PRIVATE aramis_test_support benchmark::benchmark GTest::gtest)
  aramis_warnings(aramis_apply_bench)
  add_test(NAME bench.apply.smoke COMMAND aramis_apply_bench --benchmark_min_time=0.001)
  set_tests_properties(bench.apply.smoke PROPERTIES LABELS "bench")
endif()

# The independent generator's knot demonstrations (tests/data/knot-demos-sample, gzip-compressed
# format 1): decompressed once at configure time into the build tree for the tests that read them.
set(ARAMIS_KNOT_SAMPLE_DIR "${CMAKE_CURRENT_BINARY_DIR}/knot-demos-sample")
file(MAKE_DIRECTORY "${ARAMIS_KNOT_SAMPLE_DIR}")
file(GLOB _knot_sample_gz "${PROJECT_SOURCE_DIR}/tests/data/knot-demos-sample/*.csv.gz")
foreach(_gz IN LISTS _knot_sample_gz)
  get_filename_component(_name "${_gz}" NAME)
  string(REGEX REPLACE "\\.gz$" "" _csv "${_name}")
  if(NOT EXISTS "${ARAMIS_KNOT_SAMPLE_DIR}/${_csv}" OR "${_gz}" IS_NEWER_THAN "${ARAMIS_KNOT_SAMPLE_DIR}/${_csv}")
    execute_process(COMMAND gzip -dc "${_gz}" OUTPUT_FILE "${ARAMIS_KNOT_SAMPLE_DIR}/${_csv}" RESULT_VARIABLE _rc)
    if(NOT _rc EQUAL 0)
      message(FATAL_ERROR "could not decompress ${_gz}")
    endif()
  endif()
endforeach()

# Issue 17 (docs/skill.md "Learn, then apply"): each valid demonstration of the sample learnt and applied in both of
# its scenes, every criterion of docs/skill.md "What a correct instantiation shows" checked by apply_support.hpp.
add_executable(aramis_skill_sample_tests apply_sample_test.cpp)
target_link_libraries(aramis_skill_sample_tests PRIVATE aramis_test_main)
target_compile_definitions(aramis_skill_sample_tests PRIVATE ARAMIS_KNOT_SAMPLE_DIR="${ARAMIS_KNOT_SAMPLE_DIR}"
                                                             ARAMIS_KNOT_SCENE_DIR="${PROJECT_SOURCE_DIR}/tests/data/knot-demos-sample")
aramis_warnings(aramis_skill_sample_tests)
gtest_discover_tests(aramis_skill_sample_tests DISCOVERY_MODE PRE_TEST TEST_PREFIX "skill." PROPERTIES LABELS "skill" TIMEOUT 600)
if(ARAMIS_BUILD_BENCHMARKS)
  # applyKnotSample*: a demonstration of the sample learnt and applied in its own scenes (scene1: a sphere on 1.2).
  target_compile_definitions(aramis_apply_bench PRIVATE ARAMIS_KNOT_SAMPLE_DIR="${ARAMIS_KNOT_SAMPLE_DIR}"
                                                        ARAMIS_KNOT_SCENE_DIR="${PROJECT_SOURCE_DIR}/tests/data/knot-demos-sample")
endif()
