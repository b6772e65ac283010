# Studies (issue 20, docs/study.md): task measures and the non-parametric statistics over them.
list(APPEND ARAMIS_CORE_SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/statistics.cpp
  ${CMAKE_CURRENT_LIST_DIR}/measures.cpp
  ${CMAKE_CURRENT_LIST_DIR}/run_measures.cpp
  ${CMAKE_CURRENT_LIST_DIR}/study_design.cpp
  ${CMAKE_CURRENT_LIST_DIR}/box_plot.cpp
  ${CMAKE_CURRENT_LIST_DIR}/report.cpp)
# GSL: the chi-square and normal distributions (PRIVATE: no other layer sees its headers).
find_package(GSL REQUIRED)
list(APPEND ARAMIS_CORE_PRIVATE_LIBRARIES GSL::gsl)
