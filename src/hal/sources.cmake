list(APPEND ARAMIS_CORE_SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/link_state.cpp
  ${CMAKE_CURRENT_LIST_DIR}/posix_io.cpp
  ${CMAKE_CURRENT_LIST_DIR}/force_amplifier.cpp
  ${CMAKE_CURRENT_LIST_DIR}/force_datagram.cpp
  ${CMAKE_CURRENT_LIST_DIR}/can_source.cpp
  ${CMAKE_CURRENT_LIST_DIR}/force_forwarder.cpp
  ${CMAKE_CURRENT_LIST_DIR}/udp_force_sensor.cpp
  ${CMAKE_CURRENT_LIST_DIR}/serial_port.cpp
  ${CMAKE_CURRENT_LIST_DIR}/kuka_protocol.cpp
  ${CMAKE_CURRENT_LIST_DIR}/kuka_kr6.cpp
  ${CMAKE_CURRENT_LIST_DIR}/simulated_phantom.cpp
  ${CMAKE_CURRENT_LIST_DIR}/kernel_driver_phantom.cpp
  ${CMAKE_CURRENT_LIST_DIR}/phantom_factory.cpp
  ${CMAKE_CURRENT_LIST_DIR}/simulated_pedals.cpp
  ${CMAKE_CURRENT_LIST_DIR}/simulated_instrument.cpp)
