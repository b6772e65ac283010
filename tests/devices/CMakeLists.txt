# Device links, simulators and force acquisition (label "devices"). Every test runs over a real
# pseudo-terminal, Unix socket or UDP loopback; the tools under test are the real binaries.
find_package(Threads REQUIRED)
add_executable(aramis_devices_tests
  force_decoder_test.cpp
  forced_test.cpp
  kuka_test.cpp
  phantom_device_test.cpp
  pedals_instrument_test.cpp)
target_link_libraries(aramis_devices_tests PRIVATE aramis_test_main Threads::Threads)
target_compile_definitions(aramis_devices_tests PRIVATE
  ARAMIS_FORCED="$<TARGET_FILE:aramis-forced>"
  ARAMIS_SIMAMP="$<TARGET_FILE:aramis-simamp>"
  ARAMIS_SIMKUKA="$<TARGET_FILE:aramis-simkuka>")
add_dependencies(aramis_devices_tests aramis-forced aramis-simamp aramis-simkuka)
aramis_warnings(aramis_devices_tests)
gtest_discover_tests(aramis_devices_tests DISCOVERY_MODE PRE_TEST TEST_PREFIX "devices."
  PROPERTIES LABELS "devices" TIMEOUT 60)
