# aramis-simrobot: the simulated MELFA controller as its own process (docs/hal.md "The simulator").
add_executable(aramis-simrobot simrobot_main.cpp)
target_link_libraries(aramis-simrobot PRIVATE aramis_core)
aramis_warnings(aramis-simrobot)
