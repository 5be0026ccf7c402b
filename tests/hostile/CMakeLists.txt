# Issue 15: a real local corridor5 swarm against swarm_hostile (malformed samples, a flood,
# strangers, a spoofed vehicle). Default suite (no label), about 15 s; domain 68. RUN_SERIAL: the
# flood (1,900 trajectories of 4,096 points a second) takes most of two cores.
add_executable(swarm_hostile swarm_hostile.cpp)
target_link_libraries(swarm_hostile PRIVATE swarm_dds swarm_idl CLI11::CLI11
                      nlohmann_json::nlohmann_json)

add_executable(test_hostile test_hostile.cpp)
target_include_directories(test_hostile PRIVATE ${PROJECT_SOURCE_DIR}/tests/runtime)
target_link_libraries(test_hostile PRIVATE swarm_process swarm_run_report
                      nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(test_hostile PRIVATE SWARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                SWARM_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
add_dependencies(test_hostile swarm_agent swarm_monitor swarm_hostile)
gtest_discover_tests(test_hostile PROPERTIES TIMEOUT 150 RUN_SERIAL TRUE DISCOVERY_TIMEOUT 60)
