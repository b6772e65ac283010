list(APPEND ARAMIS_CORE_SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/biquad.cpp
  ${CMAKE_CURRENT_LIST_DIR}/force_feedback.cpp
  ${CMAKE_CURRENT_LIST_DIR}/master_slave_mapping.cpp
  ${CMAKE_CURRENT_LIST_DIR}/program.cpp
  ${CMAKE_CURRENT_LIST_DIR}/script_player.cpp
  ${CMAKE_CURRENT_LIST_DIR}/skill_execution.cpp
  ${CMAKE_CURRENT_LIST_DIR}/snap_mode.cpp
  ${CMAKE_CURRENT_LIST_DIR}/teleop_session.cpp
  ${CMAKE_CURRENT_LIST_DIR}/camera_follow.cpp
  ${CMAKE_CURRENT_LIST_DIR}/tremor_canceller.cpp
  ${CMAKE_CURRENT_LIST_DIR}/virtual_contacts.cpp)
