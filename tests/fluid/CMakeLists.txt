# Fluid solver, stirring, particle tracing and virtual obstacles (docs/fluid.md).
add_executable(aramis_fluid_tests
  fluid_test.cpp
  stirring_test.cpp
  vobs_test.cpp)
target_link_libraries(aramis_fluid_tests PRIVATE aramis_test_main)
aramis_warnings(aramis_fluid_tests)
gtest_discover_tests(aramis_fluid_tests DISCOVERY_MODE PRE_TEST TEST_PREFIX "fluid." PROPERTIES LABELS "fluid" TIMEOUT 600)

# CPU and OSMesa back ends, bit for bit (needs no display: OSMesa renders into memory).
add_executable(aramis_vobs_osmesa_tests vobs_osmesa_test.cpp)
target_link_libraries(aramis_vobs_osmesa_tests PRIVATE aramis_test_main aramis_osmesa)
aramis_warnings(aramis_vobs_osmesa_tests)
aramis_discover_tests(aramis_vobs_osmesa_tests "fluid." 900 fluid osmesa slow)

# aramis-cli vobs (docs/cli.md "vobs") and the scene loader (docs/formats/scene.md).
add_executable(aramis_vobs_cli_tests vobs_cli_test.cpp)
target_link_libraries(aramis_vobs_cli_tests PRIVATE aramis_test_main)
target_compile_definitions(aramis_vobs_cli_tests PRIVATE ARAMIS_CLI="$<TARGET_FILE:aramis-cli>"
                                                         ARAMIS_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
add_dependencies(aramis_vobs_cli_tests aramis-cli)
aramis_warnings(aramis_vobs_cli_tests)
aramis_discover_tests(aramis_vobs_cli_tests "fluid." 600 fluid cli)

if(ARAMIS_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(aramis_fluid_bench fluid_bench.cpp)
  target_link_libraries(aramis_fluid_bench PRIVATE aramis_test_support aramis_osmesa benchmark::benchmark)
  aramis_warnings(aramis_fluid_bench)
  # Smoke run in the suite; the figures in docs/fluid.md come from --benchmark_repetitions=10.
  add_test(NAME bench.fluid.smoke COMMAND aramis_fluid_bench --benchmark_min_time=0.001 --benchmark_filter=Step|Cpu/2)
  set_tests_properties(bench.fluid.smoke PROPERTIES LABELS "bench" TIMEOUT 600)
endif()
