# ---- aramis_gui: the Qt widgets and windows of the application (views from aramis_view, SoQt glue), as a
# library so that the QTest GUI tests drive the same classes; aramis: the executable (main.cpp only).
# Charts: the study figures (panels/chart_widget.hpp), for this library only (libqt5charts5-dev).
find_package(Qt5 REQUIRED COMPONENTS Widgets OpenGL Test Charts)
find_package(SoQt REQUIRED)

set(ARAMIS_GUI_SOURCES
  background_task.cpp
  command_line.cpp
  device_widgets.cpp
  endoscope_video.cpp
  endoscope_view.cpp
  main_window.cpp
  master_pad.cpp
  overlay_painter.cpp
  console_bench.cpp
  panel_docking.cpp
  robot_widget.cpp
  scene_browser.cpp
  scene_object_tracker.cpp
  scene_snapshot.cpp
  setup_model.cpp
  room_setup_model.cpp
  so_console_views.cpp
  transform_editor.cpp)
# Panels (key-frame editor, learning panel, task editor, online GUI, plots) list their files here.
include(${CMAKE_CURRENT_SOURCE_DIR}/panels/sources.cmake OPTIONAL)

add_library(aramis_gui STATIC ${ARAMIS_GUI_SOURCES})
target_include_directories(aramis_gui PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(aramis_gui PUBLIC aramis_control aramis_study aramis_view SoQt::SoQt Qt5::Widgets Qt5::OpenGL Qt5::Charts)
# In the layer graph (docs/architecture.md) beside the library layers; its headers stay in src/gui.
set_property(GLOBAL APPEND PROPERTY ARAMIS_LAYERS gui)
# No Qt keyword macros (emit, signals, slots): the domain headers use such words; write Q_EMIT, Q_SLOTS.
target_compile_definitions(aramis_gui PUBLIC QT_NO_KEYWORDS)
set_target_properties(aramis_gui PROPERTIES AUTOMOC ON)
aramis_warnings(aramis_gui)

add_executable(aramis main.cpp)
target_link_libraries(aramis PRIVATE aramis_gui)
aramis_warnings(aramis)
# The application starts one simulated robot controller per track where the set-up says so (control::Launcher finds
# it beside).
add_dependencies(aramis aramis-simrobot)
