find_package(benchmark REQUIRED)
add_executable(aramis_kinematics_bench kinematics_bench.cpp)
target_link_libraries(aramis_kinematics_bench PRIVATE aramis_test_support benchmark::benchmark ${orocos_kdl_LIBRARIES})
target_include_directories(aramis_kinematics_bench SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS})
aramis_warnings(aramis_kinematics_bench)
# Smoke run in the suite (the figures in docs/ come from full runs: tools/bench.sh).
add_test(NAME bench.kinematics.smoke COMMAND aramis_kinematics_bench --benchmark_min_time=0.001)
set_tests_properties(bench.kinematics.smoke PROPERTIES LABELS "bench")
