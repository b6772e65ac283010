list(APPEND ARAMIS_CORE_SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/frame.cpp
  ${CMAKE_CURRENT_LIST_DIR}/dh_chain.cpp
  ${CMAKE_CURRENT_LIST_DIR}/robot_ik.cpp
  ${CMAKE_CURRENT_LIST_DIR}/trocar.cpp
  ${CMAKE_CURRENT_LIST_DIR}/arm_kinematics.cpp
  ${CMAKE_CURRENT_LIST_DIR}/workspace_sampler.cpp
  ${CMAKE_CURRENT_LIST_DIR}/phantom.cpp
  ${CMAKE_CURRENT_LIST_DIR}/calibration.cpp
  ${CMAKE_CURRENT_LIST_DIR}/endoscope_camera.cpp)
