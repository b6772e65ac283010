add_executable(aramis-cli main.cpp)
target_link_libraries(aramis-cli PRIVATE aramis_core)
aramis_warnings(aramis-cli)
