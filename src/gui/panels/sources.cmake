# The panels of the GUI (key-frame editor, trajectory & learning panel, task editor, online GUI, plots):
# docs/gui-panels.md. Included by src/gui/CMakeLists.txt before aramis_gui is defined.
list(APPEND ARAMIS_GUI_SOURCES
  panels/box_plot_widget.cpp
  panels/chart_widget.cpp
  panels/decomposition_timeline.cpp
  panels/devices_panel.cpp
  panels/force_progression_chart.cpp
  panels/keyframe_editor.cpp
  panels/keyframe_timeline.cpp
  panels/learning_panel.cpp
  panels/online_panel.cpp
  panels/overlay.cpp
  panels/panel_context.cpp
  panels/plot_widget.cpp
  panels/robot_execution_bar.cpp
  panels/skill_apply_panel.cpp
  panels/group_box_chart.cpp
  panels/study_figures.cpp
  panels/study_panel.cpp
  panels/task_editor.cpp)
