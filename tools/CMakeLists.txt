add_executable(setup-reach setup-reach/main.cpp)
target_link_libraries(setup-reach PRIVATE aramis_core)
aramis_warnings(setup-reach)

# Device simulators and the force forwarder (docs/protocols/).
foreach(tool aramis-forced aramis-simamp aramis-simkuka)
  add_executable(${tool} ${tool}/main.cpp)
  target_link_libraries(${tool} PRIVATE aramis_core)
  aramis_warnings(${tool})
endforeach()
add_executable(synth-demo synth-demo/main.cpp)
target_link_libraries(synth-demo PRIVATE aramis_core)
aramis_warnings(synth-demo)
