# Real processes over real Fast DDS on this host; label "runtime". Each test uses its own domain.
add_executable(test_swarm_runtime test_swarm_runtime.cpp)
target_link_libraries(test_swarm_runtime PRIVATE swarm_process swarm_run_report swarm_common nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(test_swarm_runtime PRIVATE SWARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                      SWARM_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
add_dependencies(test_swarm_runtime swarm_agent swarm_monitor swarm_launch)
gtest_discover_tests(test_swarm_runtime TEST_FILTER "-SwarmRuntimeLong.*"
                     PROPERTIES LABELS runtime TIMEOUT 600 DISCOVERY_TIMEOUT 60)
# SwarmRuntimeLong: swarm32 with real processes (domain 59), label long only, one at a time.
gtest_discover_tests(test_swarm_runtime TEST_FILTER "SwarmRuntimeLong.*"
                     PROPERTIES LABELS long TIMEOUT 900 RUN_SERIAL TRUE DISCOVERY_TIMEOUT 60)

add_executable(test_compose test_compose.cpp)
target_link_libraries(test_compose PRIVATE swarm_process swarm_run_report yaml-cpp nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(test_compose PRIVATE SWARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                SWARM_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
add_dependencies(test_compose swarm_agent swarm_monitor)
gtest_discover_tests(test_compose PROPERTIES LABELS runtime TIMEOUT 400 DISCOVERY_TIMEOUT 60)

# Issue 4 scenarios through swarm_launch (injector, vehicles, monitor); domains 55-57.
add_executable(test_obstacle_avoidance test_obstacle_avoidance.cpp)
target_link_libraries(test_obstacle_avoidance PRIVATE swarm_process swarm_run_report swarm_common nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(test_obstacle_avoidance PRIVATE SWARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                           SWARM_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
add_dependencies(test_obstacle_avoidance swarm_agent swarm_monitor swarm_launch swarm_obstacles)
gtest_discover_tests(test_obstacle_avoidance PROPERTIES LABELS runtime TIMEOUT 400 DISCOVERY_TIMEOUT 60)

# swarm_obstacles with the monitor and a vehicle; domains 50-54.
add_executable(test_obstacles_runtime test_obstacles_runtime.cpp)
target_link_libraries(test_obstacles_runtime PRIVATE swarm_process swarm_run_report nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(test_obstacles_runtime PRIVATE SWARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                          SWARM_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
add_dependencies(test_obstacles_runtime swarm_agent swarm_monitor swarm_obstacles)
gtest_discover_tests(test_obstacles_runtime PROPERTIES LABELS runtime TIMEOUT 300 DISCOVERY_TIMEOUT 60)

# Issue 6 faults in real processes (kill and restart, clock offset); domains 46 and 48.
add_executable(test_faults test_faults.cpp)
target_link_libraries(test_faults PRIVATE swarm_process swarm_run_report nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(test_faults PRIVATE SWARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                               SWARM_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
add_dependencies(test_faults swarm_agent swarm_monitor)
gtest_discover_tests(test_faults PROPERTIES LABELS runtime TIMEOUT 400 DISCOVERY_TIMEOUT 60)

# Issue 16: six-vehicle swarms in real maps (FR-079 OctoMap scan, MovingAI DA1 crop; domains 72
# and 73), their report and MCAP export read back (node, tests/report/check_mcap.mjs), and bad map
# files given to every tool that reads scenarios (exit 3 before DDS; domain 75 in case).
add_executable(test_maps_runtime test_maps_runtime.cpp)
target_link_libraries(test_maps_runtime PRIVATE swarm_process swarm_run_report swarm_common octomap_iface nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(test_maps_runtime PRIVATE SWARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                     SWARM_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
                                                     SWARM_NODE="${SWARM_NODE}")
add_dependencies(test_maps_runtime swarm_agent swarm_monitor swarm_launch swarm_report)
gtest_discover_tests(test_maps_runtime PROPERTIES LABELS runtime TIMEOUT 300 DISCOVERY_TIMEOUT 60)
