# The model layer's readers: set-ups and the value ranges of every shipped configuration file (label "unit").
add_executable(aramis_model_tests setup_test.cpp config_ranges_test.cpp)
target_link_libraries(aramis_model_tests PRIVATE aramis_test_main)
aramis_warnings(aramis_model_tests)
gtest_discover_tests(aramis_model_tests DISCOVERY_MODE PRE_TEST PROPERTIES LABELS "unit")
