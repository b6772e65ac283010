list(APPEND ARAMIS_CORE_SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/loop_timing.cpp
  ${CMAKE_CURRENT_LIST_DIR}/control_unit.cpp
  ${CMAKE_CURRENT_LIST_DIR}/simulated_robots.cpp)
