add_executable(aramis-cli main.cpp args.cpp ik_command.cpp obb_command.cpp reach_command.cpp keyframes_command.cpp)
target_link_libraries(aramis-cli PRIVATE aramis_core)
aramis_warnings(aramis-cli)
