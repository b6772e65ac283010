list(APPEND ARAMIS_CORE_SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/row_pool.cpp
  ${CMAKE_CURRENT_LIST_DIR}/flag_grid.cpp
  ${CMAKE_CURRENT_LIST_DIR}/navier_stokes.cpp
  ${CMAKE_CURRENT_LIST_DIR}/pressure_poisson.cpp
  ${CMAKE_CURRENT_LIST_DIR}/stirring_path.cpp
  ${CMAKE_CURRENT_LIST_DIR}/particle_tracer.cpp
  ${CMAKE_CURRENT_LIST_DIR}/path_detour.cpp
  ${CMAKE_CURRENT_LIST_DIR}/stirred_flow.cpp
  ${CMAKE_CURRENT_LIST_DIR}/grid_plane.cpp)
list(APPEND ARAMIS_CORE_SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/virtual_obstacles.cpp
  ${CMAKE_CURRENT_LIST_DIR}/vobs_cpu_kernel.cpp
  ${CMAKE_CURRENT_LIST_DIR}/vobs_cpu_lanes.cpp)
# The CPU instances of shaders/vobs_kernel.glsl must do the shader's binary32 operations, unfused.
set_source_files_properties(${CMAKE_CURRENT_LIST_DIR}/vobs_cpu_kernel.cpp ${CMAKE_CURRENT_LIST_DIR}/vobs_cpu_lanes.cpp
                            PROPERTIES COMPILE_OPTIONS "-ffp-contract=off")
