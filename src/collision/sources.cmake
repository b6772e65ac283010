list(APPEND ARAMIS_CORE_SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/obb.cpp
  ${CMAKE_CURRENT_LIST_DIR}/collision_model.cpp
  ${CMAKE_CURRENT_LIST_DIR}/scene_objects.cpp)
