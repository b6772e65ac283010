# Studies (docs/study.md): task measures and the non-parametric statistics over them.
list(APPEND ARAMIS_CORE_SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/statistics.cpp
  ${CMAKE_CURRENT_LIST_DIR}/measures.cpp
  ${CMAKE_CURRENT_LIST_DIR}/run_measures.cpp
  ${CMAKE_CURRENT_LIST_DIR}/study_design.cpp
  ${CMAKE_CURRENT_LIST_DIR}/svg_plot.cpp
  ${CMAKE_CURRENT_LIST_DIR}/box_plot.cpp
  ${CMAKE_CURRENT_LIST_DIR}/group_plot.cpp
  ${CMAKE_CURRENT_LIST_DIR}/force_progression.cpp
  ${CMAKE_CURRENT_LIST_DIR}/force_plot.cpp
  ${CMAKE_CURRENT_LIST_DIR}/svg_png.cpp
  ${CMAKE_CURRENT_LIST_DIR}/report.cpp)
# GSL: the chi-square and normal distributions (PRIVATE: no other layer sees its headers).
find_package(GSL REQUIRED)
list(APPEND ARAMIS_CORE_PRIVATE_LIBRARIES GSL::gsl)
# librsvg and cairo: the report's figures as PNG, rendered from their SVG (svg_png.cpp; PRIVATE as GSL).
find_package(PkgConfig REQUIRED)
pkg_check_modules(RSVG REQUIRED IMPORTED_TARGET librsvg-2.0 cairo)
list(APPEND ARAMIS_CORE_PRIVATE_LIBRARIES PkgConfig::RSVG)
# glib's macros (TRUE, MIN, MAX, ...) stay out of the other files' unity batches.
set_source_files_properties(${CMAKE_CURRENT_LIST_DIR}/svg_png.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
