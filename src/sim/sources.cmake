list(APPEND ARAMIS_CORE_SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/sim_robot.cpp
  ${CMAKE_CURRENT_LIST_DIR}/sim_robot_process.cpp)
