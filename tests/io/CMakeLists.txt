# The io layer: trajectory CSV files, text helpers (label "unit").
add_executable(aramis_io_tests trajectory_csv_test.cpp text_test.cpp)
target_link_libraries(aramis_io_tests PRIVATE aramis_test_main)
aramis_warnings(aramis_io_tests)
gtest_discover_tests(aramis_io_tests DISCOVERY_MODE PRE_TEST PROPERTIES LABELS "unit")
