add_executable(aramis-cli
  main.cpp
  ik_command.cpp
  obb_command.cpp
  reach_command.cpp
  vobs_command.cpp
  teleop_command.cpp
  db_command.cpp
  robot_command.cpp
  rt_bench_command.cpp
  skill_command.cpp
  skill_support.cpp
  skill_evaluate_command.cpp
  keyframes_command.cpp
  robot_execution.cpp
  study_command.cpp
  console_command.cpp)
# aramis_osmesa for `vobs --backend osmesa` (GL through OSMesa, no display; still no Qt or Coin)
target_link_libraries(aramis-cli PRIVATE aramis_core aramis_osmesa)
aramis_warnings(aramis-cli)
