# Kinematics (docs/kinematics.md): frames, DH chains, robot IK against Orocos KDL, trocar kinematics, the PHANToM,
# calibration and the endoscope camera (label "unit").
add_executable(aramis_kinematics_tests frame_test.cpp robot_ik_test.cpp trocar_test.cpp phantom_test.cpp
                                       calibration_test.cpp endoscope_camera_test.cpp)
target_link_libraries(aramis_kinematics_tests PRIVATE aramis_test_main ${orocos_kdl_LIBRARIES})
target_include_directories(aramis_kinematics_tests SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS})
aramis_warnings(aramis_kinematics_tests)
gtest_discover_tests(aramis_kinematics_tests DISCOVERY_MODE PRE_TEST PROPERTIES LABELS "unit")
