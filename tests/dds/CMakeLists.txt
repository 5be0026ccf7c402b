# Fast DDS adapter tests (issue 3), ctest label "dds". Multi-process tests start dds_probe
# (and `fastdds discovery`) as real processes, each test on its own DDS domain (100+).
include(GoogleTest)

# support/synthetic.h, and the child processes of coordinator_tools/process (swarm_process).
add_library(swarm_dds_test_support INTERFACE)
target_include_directories(swarm_dds_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(swarm_dds_test_support INTERFACE swarm_common swarm_process)

add_executable(dds_probe dds_probe.cpp)
target_include_directories(dds_probe PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dds_probe PRIVATE swarm_dds swarm_cli CLI11::CLI11 nlohmann_json::nlohmann_json)

add_executable(dds_xml_check dds_xml_check.cpp)
target_link_libraries(dds_xml_check PRIVATE swarm_dds)

function(swarm_dds_test name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE swarm_dds swarm_dds_test_support
                        nlohmann_json::nlohmann_json GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE SWARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             SWARM_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
  add_dependencies(${name} dds_probe dds_xml_check)
  gtest_discover_tests(${name} PROPERTIES LABELS dds DISCOVERY_TIMEOUT 60)
endfunction()

swarm_dds_test(dds_convert_test)
swarm_dds_test(dds_transport_test)
swarm_dds_test(dds_multiprocess_test)
swarm_dds_test(dds_profiles_test)
# The delaying transport of --inject-delay-ms (issue 6); domains 80-81.
swarm_dds_test(dds_delay_test)
