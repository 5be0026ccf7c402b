# ROS 2 mirror tests (issue 7), ctest label "ros2": a plain Fast DDS subscriber using only the
# ROS 2 topic and type names (generated PubSubTypes) receives what swarm::dds::Ros2Mirror
# publishes. Domains 163-165 are reserved for these tests.
include(GoogleTest)

add_executable(ros2_mirror_test ${CMAKE_CURRENT_LIST_DIR}/ros2_mirror_test.cpp)
target_link_libraries(ros2_mirror_test PRIVATE swarm_dds swarm_ros2_idl GTest::gtest_main)
gtest_discover_tests(ros2_mirror_test PROPERTIES LABELS ros2 DISCOVERY_TIMEOUT 60)
