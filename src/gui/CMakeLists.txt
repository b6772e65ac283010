# ---- aramis: the Qt GUI application (views from aramis_view, widgets from Qt, SoQt glue).
find_package(Qt5 REQUIRED COMPONENTS Widgets OpenGL)
find_package(SoQt REQUIRED)

add_executable(aramis
  main.cpp
  command_line.cpp
  demo_motion.cpp
  main_window.cpp
  scene_snapshot.cpp)
target_link_libraries(aramis PRIVATE aramis_view SoQt::SoQt Qt5::Widgets Qt5::OpenGL)
# No Qt keyword macros (emit, signals, slots): the domain headers use such words; write Q_EMIT, Q_SLOTS.
target_compile_definitions(aramis PRIVATE QT_NO_KEYWORDS)
aramis_warnings(aramis)
