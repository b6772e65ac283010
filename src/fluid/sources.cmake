list(APPEND ARAMIS_CORE_SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/row_pool.cpp
  ${CMAKE_CURRENT_LIST_DIR}/flag_grid.cpp
  ${CMAKE_CURRENT_LIST_DIR}/navier_stokes.cpp
  ${CMAKE_CURRENT_LIST_DIR}/stirring_path.cpp
  ${CMAKE_CURRENT_LIST_DIR}/particle_tracer.cpp
  ${CMAKE_CURRENT_LIST_DIR}/path_detour.cpp
  ${CMAKE_CURRENT_LIST_DIR}/stirred_flow.cpp
  ${CMAKE_CURRENT_LIST_DIR}/grid_plane.cpp)
