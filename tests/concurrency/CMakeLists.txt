# Lock-free single-writer structures shared by the real-time threads (label "concurrency").
find_package(Threads REQUIRED)
add_executable(aramis_concurrency_tests seqlock_test.cpp spsc_ring_test.cpp)
target_link_libraries(aramis_concurrency_tests PRIVATE aramis_test_main Threads::Threads)
aramis_warnings(aramis_concurrency_tests)
gtest_discover_tests(aramis_concurrency_tests DISCOVERY_MODE PRE_TEST PROPERTIES LABELS "concurrency")
