# ---- The headless layers (no Qt widgets, no Coin), one static library each (cmake/AramisLayers.cmake) ----
# Each layer folder lists its sources in sources.cmake (appended to ARAMIS_CORE_SOURCES) and the libraries only it
# links in ARAMIS_CORE_PRIVATE_LIBRARIES. The USES lists are the layer graph of docs/architecture.md, reduced: a
# layer also sees what the layers it uses see. Order matters: a layer is declared after what it uses.
include(${PROJECT_SOURCE_DIR}/cmake/AramisLayers.cmake)
find_package(Threads REQUIRED)

# core_layer(NAME [USES ...]): the layer's sources and private libraries from src/NAME/sources.cmake.
macro(core_layer name)
  set(ARAMIS_CORE_SOURCES)
  set(ARAMIS_CORE_PRIVATE_LIBRARIES)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${name}/sources.cmake)
    include(${CMAKE_CURRENT_SOURCE_DIR}/${name}/sources.cmake)
  endif()
  aramis_layer(${name} SOURCES ${ARAMIS_CORE_SOURCES} PRIVATE_LIBS ${ARAMIS_CORE_PRIVATE_LIBRARIES} ${ARGN})
endmacro()

core_layer(kinematics PUBLIC_LIBS Eigen3::Eigen)
core_layer(concurrency)
core_layer(io USES kinematics PUBLIC_LIBS nlohmann_json::nlohmann_json)
core_layer(model USES io)
target_compile_definitions(aramis_model PRIVATE ARAMIS_SOURCE_DATA_DIR="${ARAMIS_SOURCE_DATA_DIR}"
  ARAMIS_BUILD_DIR="${PROJECT_BINARY_DIR}" ARAMIS_INSTALL_DATA_DIR="${CMAKE_INSTALL_FULL_DATADIR}/aramis")
core_layer(collision USES model)
core_layer(storage USES concurrency io PUBLIC_LIBS Threads::Threads)
core_layer(hal USES concurrency model PUBLIC_LIBS Threads::Threads)
core_layer(teleop USES collision)
core_layer(trajectory USES collision)
core_layer(fluid USES collision)
core_layer(skill USES fluid storage trajectory)
core_layer(study USES model storage)
core_layer(sim USES hal)
core_layer(control USES sim skill teleop)

# aramis_core: every headless layer, for the tools and tests that use the whole core.
add_library(aramis_core INTERFACE)
add_library(aramis::core ALIAS aramis_core)
set_target_properties(aramis_core PROPERTIES EXPORT_NAME core)
target_link_libraries(aramis_core INTERFACE aramis_control aramis_study)

add_subdirectory(osmesa)
add_subdirectory(cli)
add_subdirectory(sim)
if(ARAMIS_BUILD_GUI)
  add_subdirectory(view)
  add_subdirectory(gui)
endif()
