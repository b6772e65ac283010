# Studies (docs/study.md): aramis-cli study stats against SciPy, the oracle
# (scipy_oracle.py, run with the system python3 and python3-scipy; tests only); study report's files parsed as
# XML by svg_check.py (python3's standard library), its PNGs decoded with cairo.
find_package(PkgConfig REQUIRED)
pkg_check_modules(STUDY_TEST_CAIRO REQUIRED IMPORTED_TARGET cairo)
add_executable(aramis_study_tests study_stats_test.cpp run_measures_test.cpp study_design_test.cpp
                                  study_pipeline_test.cpp study_report_test.cpp study_figures_test.cpp)
target_link_libraries(aramis_study_tests PRIVATE aramis_test_main PkgConfig::STUDY_TEST_CAIRO)
target_compile_definitions(aramis_study_tests PRIVATE ARAMIS_CLI="$<TARGET_FILE:aramis-cli>"
                                                      ARAMIS_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data"
                                                      ARAMIS_STUDY_ORACLE="${CMAKE_CURRENT_SOURCE_DIR}/scipy_oracle.py"
                                                      ARAMIS_STUDY_SVG_CHECK="${CMAKE_CURRENT_SOURCE_DIR}/svg_check.py")
add_dependencies(aramis_study_tests aramis-cli)
aramis_warnings(aramis_study_tests)
gtest_discover_tests(aramis_study_tests DISCOVERY_MODE PRE_TEST TEST_PREFIX "study." PROPERTIES LABELS "study")
