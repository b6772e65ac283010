# Skill transfer I (docs/skill.md): task patterns, event detection, decomposition,
# features, the knowledge-base interface, the demonstration synthesizer and the JIGSAWS importer.
list(APPEND ARAMIS_CORE_SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/task.cpp
  ${CMAKE_CURRENT_LIST_DIR}/task_expand.cpp
  ${CMAKE_CURRENT_LIST_DIR}/events.cpp
  ${CMAKE_CURRENT_LIST_DIR}/decomposition.cpp
  ${CMAKE_CURRENT_LIST_DIR}/demo_synth.cpp
  ${CMAKE_CURRENT_LIST_DIR}/features.cpp
  ${CMAKE_CURRENT_LIST_DIR}/sync_network.cpp
  ${CMAKE_CURRENT_LIST_DIR}/learner.cpp
  ${CMAKE_CURRENT_LIST_DIR}/knowledge_base.cpp
  ${CMAKE_CURRENT_LIST_DIR}/jigsaws.cpp
  # Skill transfer II (docs/skill.md "Instantiation"): instantiation of a learned task in a new scene (skill apply).
  ${CMAKE_CURRENT_LIST_DIR}/instantiation/instantiation.cpp
  ${CMAKE_CURRENT_LIST_DIR}/instantiation/instantiation_settings.cpp
  ${CMAKE_CURRENT_LIST_DIR}/instantiation/instantiation_linear.cpp
  ${CMAKE_CURRENT_LIST_DIR}/instantiation/instantiation_sync.cpp
  ${CMAKE_CURRENT_LIST_DIR}/instantiation/instantiation_fluid.cpp
  ${CMAKE_CURRENT_LIST_DIR}/instantiation/instantiation_programmed.cpp
  ${CMAKE_CURRENT_LIST_DIR}/instantiation/instantiation_schedule.cpp
  ${CMAKE_CURRENT_LIST_DIR}/instantiation/instantiation_check.cpp
  ${CMAKE_CURRENT_LIST_DIR}/instantiation/instantiation_detour.cpp
  ${CMAKE_CURRENT_LIST_DIR}/skill_preview.cpp
  # Skill evaluation (thesis 6.2, docs/skill.md "Placements and evaluation"): placements in a set-up and the criteria at each.
  ${CMAKE_CURRENT_LIST_DIR}/placement.cpp
  ${CMAKE_CURRENT_LIST_DIR}/evaluation.cpp
  ${CMAKE_CURRENT_LIST_DIR}/evaluation_run.cpp
  ${CMAKE_CURRENT_LIST_DIR}/evaluation_plot.cpp)
