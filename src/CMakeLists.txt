# ---- aramis_core: headless models and algorithms (no Qt widgets, no Coin) ----
# Each layer folder lists its own sources in sources.cmake (appended to ARAMIS_CORE_SOURCES).
set(ARAMIS_CORE_SOURCES)
foreach(layer io model kinematics collision trajectory storage)
  include(${CMAKE_CURRENT_SOURCE_DIR}/${layer}/sources.cmake)
endforeach()
add_library(aramis_core STATIC ${ARAMIS_CORE_SOURCES})
target_include_directories(aramis_core PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(aramis_core PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json)
target_link_libraries(aramis_core PRIVATE ${ARAMIS_CORE_PRIVATE_LIBRARIES})
target_compile_definitions(aramis_core PRIVATE ARAMIS_SOURCE_DATA_DIR="${ARAMIS_SOURCE_DATA_DIR}")
aramis_warnings(aramis_core)

add_subdirectory(cli)
if(ARAMIS_BUILD_GUI)
  add_subdirectory(view)
  add_subdirectory(gui)
endif()
