# Storage layer (docs/storage.md). The suite runs against SQLite and against a private MariaDB server
# that the ctest fixture below starts (mariadb_server.sh: own data directory, socket and loopback port) and
# stops afterwards; the MariaDB cases fail, never skip, when its env file is missing.
find_package(SQLite3 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(MARIADB_TEST REQUIRED IMPORTED_TARGET libmariadb)

set(ARAMIS_MARIADB_DIR ${CMAKE_CURRENT_BINARY_DIR}/mariadb)
set(ARAMIS_MARIADB_SCRIPT ${CMAKE_CURRENT_SOURCE_DIR}/mariadb_server.sh)

add_test(NAME storage.mariadb.start COMMAND ${ARAMIS_MARIADB_SCRIPT} start ${ARAMIS_MARIADB_DIR})
set_tests_properties(storage.mariadb.start PROPERTIES FIXTURES_SETUP mariadb LABELS "storage" TIMEOUT 120)
add_test(NAME storage.mariadb.stop COMMAND ${ARAMIS_MARIADB_SCRIPT} stop ${ARAMIS_MARIADB_DIR})
set_tests_properties(storage.mariadb.stop PROPERTIES FIXTURES_CLEANUP mariadb LABELS "storage" TIMEOUT 60)

add_executable(aramis_storage_tests
  store_test.cpp
  store_errors_test.cpp
  recorder_test.cpp
  db_cli_test.cpp)
target_link_libraries(aramis_storage_tests PRIVATE aramis_test_main SQLite::SQLite3 PkgConfig::MARIADB_TEST)
target_compile_definitions(aramis_storage_tests PRIVATE ARAMIS_TEST_MARIADB_ENV="${ARAMIS_MARIADB_DIR}/env"
                                                        ARAMIS_CLI="$<TARGET_FILE:aramis-cli>")
add_dependencies(aramis_storage_tests aramis-cli)
aramis_warnings(aramis_storage_tests)
gtest_discover_tests(aramis_storage_tests DISCOVERY_MODE PRE_TEST TEST_PREFIX "storage."
                     PROPERTIES LABELS "storage" FIXTURES_REQUIRED mariadb TIMEOUT 300)

# Acceptance: record-bench at 4 x 1 kHz for 60 s while its own MariaDB server (a second fixture, so that killing
# it disturbs no other test) is SIGKILLed and restarted twice.
set(ARAMIS_MARIADB_KILL_DIR ${CMAKE_CURRENT_BINARY_DIR}/mariadb-kill)
add_test(NAME storage.mariadb_kill.start COMMAND ${ARAMIS_MARIADB_SCRIPT} start ${ARAMIS_MARIADB_KILL_DIR})
set_tests_properties(storage.mariadb_kill.start PROPERTIES FIXTURES_SETUP mariadb_kill LABELS "storage;slow" TIMEOUT 120)
add_test(NAME storage.mariadb_kill.stop COMMAND ${ARAMIS_MARIADB_SCRIPT} stop ${ARAMIS_MARIADB_KILL_DIR})
set_tests_properties(storage.mariadb_kill.stop PROPERTIES FIXTURES_CLEANUP mariadb_kill LABELS "storage;slow" TIMEOUT 60)
add_test(NAME storage.record_bench_survives_server_kills
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/record_bench_kill_test.sh $<TARGET_FILE:aramis-cli> ${ARAMIS_MARIADB_SCRIPT}
                 ${ARAMIS_MARIADB_KILL_DIR})
set_tests_properties(storage.record_bench_survives_server_kills PROPERTIES
                     FIXTURES_REQUIRED mariadb_kill LABELS "storage;slow" TIMEOUT 300)

if(ARAMIS_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(aramis_storage_bench storage_bench.cpp)
  target_link_libraries(aramis_storage_bench PRIVATE aramis_test_support benchmark::benchmark)
    target_compile_definitions(aramis_storage_bench PRIVATE ARAMIS_TEST_MARIADB_ENV="${ARAMIS_MARIADB_DIR}/env"
                                                          ARAMIS_MARIADB_SCRIPT="${ARAMIS_MARIADB_SCRIPT}")
  aramis_warnings(aramis_storage_bench)
  # Smoke run against the fixture's server; the figures in docs/storage.md come from full runs.
  add_test(NAME bench.storage.smoke COMMAND aramis_storage_bench --benchmark_min_time=0.001)
  set_tests_properties(bench.storage.smoke PROPERTIES LABELS "bench" FIXTURES_REQUIRED mariadb)
endif()
