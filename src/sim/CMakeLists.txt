# aramis-simrobot: the simulated MELFA controller as its own process (formats.md 3.6).
add_executable(aramis-simrobot simrobot_main.cpp)
target_link_libraries(aramis-simrobot PRIVATE aramis_core)
aramis_warnings(aramis-simrobot)
