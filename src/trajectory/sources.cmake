list(APPEND ARAMIS_CORE_SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/keyframe_plan.cpp
  ${CMAKE_CURRENT_LIST_DIR}/sigmoid_ramp.cpp
  ${CMAKE_CURRENT_LIST_DIR}/keyframe_trajectory.cpp
  ${CMAKE_CURRENT_LIST_DIR}/planning_config.cpp
  ${CMAKE_CURRENT_LIST_DIR}/plan_checker.cpp
  ${CMAKE_CURRENT_LIST_DIR}/trajectory_executor.cpp
  ${CMAKE_CURRENT_LIST_DIR}/recorded_plan.cpp)
