list(APPEND ARAMIS_CORE_SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/json_reader.cpp
  ${CMAKE_CURRENT_LIST_DIR}/robot_description.cpp
  ${CMAKE_CURRENT_LIST_DIR}/instrument_description.cpp
  ${CMAKE_CURRENT_LIST_DIR}/setup.cpp
  ${CMAKE_CURRENT_LIST_DIR}/workspace_reach.cpp
  ${CMAKE_CURRENT_LIST_DIR}/phantom_description.cpp
  ${CMAKE_CURRENT_LIST_DIR}/scene.cpp)
