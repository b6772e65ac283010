add_executable(setup-reach setup-reach/main.cpp)
target_link_libraries(setup-reach PRIVATE aramis_core)
aramis_warnings(setup-reach)
