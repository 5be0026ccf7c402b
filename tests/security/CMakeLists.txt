# DDS Security (issue 6): certificates from scripts/make_certs at test time, the secured swarm
# via swarm_launch and forged trajectories from swarm_intruder; labels "security" and "runtime".
# Domains 60-65, 76 and 77.
add_executable(swarm_intruder swarm_intruder.cpp)
target_link_libraries(swarm_intruder PRIVATE swarm_dds swarm_dds_test_support swarm_idl swarm_cli swarm_common
                      CLI11::CLI11 nlohmann_json::nlohmann_json)

add_executable(test_security test_security.cpp)
target_link_libraries(test_security PRIVATE swarm_process swarm_run_report swarm_dds swarm_dds_test_support
                      nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(test_security PRIVATE SWARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                 SWARM_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
add_dependencies(test_security swarm_agent swarm_monitor swarm_launch swarm_intruder)
# Both labels through the directory: a list in gtest_discover_tests' PROPERTIES loses its ";".
set_property(DIRECTORY PROPERTY LABELS security runtime)
gtest_discover_tests(test_security PROPERTIES TIMEOUT 600 DISCOVERY_TIMEOUT 60)
