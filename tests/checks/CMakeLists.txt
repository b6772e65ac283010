# Code-base checks (label "checks"): formatting, clang-tidy, the layering rule and the doc references. They read the sources, not the
# configuration, so tools/dev.sh runs them once, in the main build (ctest -LE checks elsewhere).
find_program(ARAMIS_CLANG_FORMAT clang-format)
find_program(ARAMIS_CLANG_TIDY clang-tidy)
set(ARAMIS_CHECKS_DIR ${CMAKE_CURRENT_SOURCE_DIR})

add_test(NAME format COMMAND bash ${ARAMIS_CHECKS_DIR}/check_format.sh ${PROJECT_SOURCE_DIR})
if(ARAMIS_CLANG_FORMAT)
  set_tests_properties(format PROPERTIES ENVIRONMENT "CLANG_FORMAT=${ARAMIS_CLANG_FORMAT}")
endif()

add_test(NAME tidy COMMAND bash ${ARAMIS_CHECKS_DIR}/check_tidy.sh ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR})
if(ARAMIS_CLANG_TIDY)
  set_tests_properties(tidy PROPERTIES ENVIRONMENT "CLANG_TIDY=${ARAMIS_CLANG_TIDY}")
endif()
set_tests_properties(tidy PROPERTIES TIMEOUT 900)

# An executable that links only aramis_core (with every library on the link line recorded, so ldd shows all).
add_executable(aramis_layering_probe layering_probe.cpp)
target_link_libraries(aramis_layering_probe PRIVATE aramis_core)
target_link_options(aramis_layering_probe PRIVATE -Wl,--no-as-needed)
aramis_warnings(aramis_layering_probe)
add_test(NAME layering
  COMMAND bash ${ARAMIS_CHECKS_DIR}/check_layering.sh ${PROJECT_SOURCE_DIR} $<TARGET_FILE:aramis_layering_probe>)

# The layer targets' graph equals docs/architecture.md "Layer targets", and each layer's compilation reaches only the
# headers of the layers it may use (check_layers.py reads aramis-layers.txt and compile_commands.json).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME layers COMMAND ${Python3_EXECUTABLE} ${ARAMIS_CHECKS_DIR}/check_layers.py ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR})

# cmake --install into a temporary prefix and a project of one's own on find_package(aramis) (tests/package).
add_test(NAME package COMMAND bash ${ARAMIS_CHECKS_DIR}/check_package.sh ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR})
set_tests_properties(package PROPERTIES TIMEOUT 300)

# Every docs/<name>.md the sources cite exists, and nothing cites the specification files kept outside the
# repository (docs/contracts.md).
add_test(NAME docrefs COMMAND bash ${ARAMIS_CHECKS_DIR}/check_docrefs.sh ${PROJECT_SOURCE_DIR})

set_tests_properties(format tidy layering layers package docrefs PROPERTIES LABELS "checks")
