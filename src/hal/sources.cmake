list(APPEND ARAMIS_CORE_SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/link_state.cpp
  ${CMAKE_CURRENT_LIST_DIR}/mxt_packet.cpp
  ${CMAKE_CURRENT_LIST_DIR}/r3_protocol.cpp
  ${CMAKE_CURRENT_LIST_DIR}/net.cpp
  ${CMAKE_CURRENT_LIST_DIR}/mitsubishi_6sl.cpp)
