list(APPEND ARAMIS_CORE_SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/force_profile.cpp
  ${CMAKE_CURRENT_LIST_DIR}/kuka_server.cpp
  ${CMAKE_CURRENT_LIST_DIR}/sim_robot.cpp
  ${CMAKE_CURRENT_LIST_DIR}/sim_robot_process.cpp)
