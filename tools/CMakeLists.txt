add_executable(setup-reach setup-reach/main.cpp)
target_link_libraries(setup-reach PRIVATE aramis_core)
aramis_warnings(setup-reach)

add_executable(synth-demo synth-demo/main.cpp)
target_link_libraries(synth-demo PRIVATE aramis_core)
aramis_warnings(synth-demo)
