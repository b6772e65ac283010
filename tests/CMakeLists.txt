find_package(GTest REQUIRED)
include(GoogleTest)

# gtest_discover_tests(... PROPERTIES LABELS "a;b" TIMEOUT n) keeps only the first label and drops the properties
# after it (CMake 3.25 splits the list into separate arguments), so the "slow" label did not reach the tests that
# carry it and the sanitizer stages ran them. aramis_discover_tests sets the whole list and the timeout on every
# test discovered from `target` (its TEST_LIST), from an include file that ctest reads after the discovery's own.
function(aramis_discover_tests target prefix timeout)
  set(labels ${ARGN})
  gtest_discover_tests(${target} DISCOVERY_MODE PRE_TEST TEST_PREFIX "${prefix}" TEST_LIST ${target}_TESTS)
  set(file "${CMAKE_CURRENT_BINARY_DIR}/${target}_labels.cmake")
  file(WRITE "${file}" "set_tests_properties(\${${target}_TESTS} PROPERTIES LABELS \"${labels}\" TIMEOUT ${timeout})\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES "${file}")
endfunction()

# Test-only references (never linked into the product): Orocos KDL for numeric IK.
find_package(orocos_kdl REQUIRED)

# The test-support targets (tests/support): helpers shared by the test folders, included as "NAME.hpp", and the
# private headers of src/ that tests exercise, included as "LAYER/NAME.hpp". aramis_test_main adds GoogleTest's
# main. Every test and benchmark program links one of them; none reaches another folder by a relative path.
add_library(aramis_test_support INTERFACE)
target_include_directories(aramis_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/support ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(aramis_test_support INTERFACE aramis_core)
target_compile_definitions(aramis_test_support INTERFACE ARAMIS_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
add_library(aramis_test_main STATIC support/test_main.cpp)
target_link_libraries(aramis_test_main PUBLIC aramis_test_support GTest::gtest)
aramis_warnings(aramis_test_main)

# The tests of the lowest layers (label "unit").
add_subdirectory(kinematics)
add_subdirectory(io)
add_subdirectory(model)

if(ARAMIS_BUILD_GUI)
  add_subdirectory(gui)
endif()

# Command-line contracts on the real aramis-cli binary.
add_executable(aramis_cli_tests cli/cli_test.cpp cli/bad_input_test.cpp cli/json_reader_test.cpp
                                 cli/atomic_file_test.cpp cli/bad_input_corpus_test.cpp)
target_link_libraries(aramis_cli_tests PRIVATE aramis_test_main)
target_compile_definitions(aramis_cli_tests PRIVATE ARAMIS_CLI="$<TARGET_FILE:aramis-cli>"
                                                   ARAMIS_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
add_dependencies(aramis_cli_tests aramis-cli)
aramis_warnings(aramis_cli_tests)
gtest_discover_tests(aramis_cli_tests DISCOVERY_MODE PRE_TEST PROPERTIES LABELS "cli")

if(ARAMIS_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
add_subdirectory(checks)
add_subdirectory(collision)
add_subdirectory(concurrency)
add_subdirectory(teleop)
add_subdirectory(trajectory)
add_subdirectory(storage)
add_subdirectory(devices)
add_subdirectory(hal)
add_subdirectory(control)
add_subdirectory(fluid)
add_subdirectory(skill)
add_subdirectory(study)

# The test programs of the threaded layers and the processes they start: the ThreadSanitizer stage of
# tools/dev.sh builds only this target (its ctest selects the same labels), not the whole tree.
add_custom_target(aramis_threaded_tests)
foreach(dir concurrency storage hal control devices teleop)
  get_directory_property(dir_targets DIRECTORY ${dir} BUILDSYSTEM_TARGETS)
  if(dir_targets)
    add_dependencies(aramis_threaded_tests ${dir_targets})
  endif()
endforeach()
add_dependencies(aramis_threaded_tests aramis-cli aramis-simrobot aramis-forced aramis-simamp)
