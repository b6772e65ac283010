list(APPEND ARAMIS_CORE_SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/loop_timing.cpp
  ${CMAKE_CURRENT_LIST_DIR}/control_unit.cpp
  ${CMAKE_CURRENT_LIST_DIR}/link_settings.cpp
  ${CMAKE_CURRENT_LIST_DIR}/launcher.cpp
  ${CMAKE_CURRENT_LIST_DIR}/launcher_robot.cpp
  ${CMAKE_CURRENT_LIST_DIR}/launcher_devices.cpp
  ${CMAKE_CURRENT_LIST_DIR}/teleop_link.cpp
  ${CMAKE_CURRENT_LIST_DIR}/console_loop.cpp
  ${CMAKE_CURRENT_LIST_DIR}/live_console.cpp
  ${CMAKE_CURRENT_LIST_DIR}/scene_gate.cpp
  ${CMAKE_CURRENT_LIST_DIR}/trajectory_player.cpp
  ${CMAKE_CURRENT_LIST_DIR}/skill_trigger.cpp)
