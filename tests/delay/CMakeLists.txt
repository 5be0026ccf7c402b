# Issue 6, "Delay": randomized corridor5 variants through swarm_launch --inject-delay-ms.
# delay_sample (2 runs at 300 ms, domains 82-83) runs with the default suite; delay_sweep
# (20 variants x 50/100/200/300 ms, domains 84-99, ~30-45 min on 2 cores) carries "long".
# Each flies two launches at a time, so neither shares the machine with other tests.
add_executable(test_delay_sweep test_delay_sweep.cpp)
target_link_libraries(test_delay_sweep PRIVATE swarm_process swarm_run_report yaml-cpp nlohmann_json::nlohmann_json
                      GTest::gtest_main)
target_compile_definitions(test_delay_sweep PRIVATE SWARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                    SWARM_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
add_dependencies(test_delay_sweep swarm_agent swarm_monitor swarm_launch swarm_obstacles swarm_report)

add_test(NAME delay_variants COMMAND test_delay_sweep --gtest_filter=DelaySweep.VariantsAreReproducibleAndDistinct)
set_tests_properties(delay_variants PROPERTIES LABELS "core;delay" TIMEOUT 60)
add_test(NAME delay_sample COMMAND test_delay_sweep --gtest_filter=DelaySweep.Sample)
set_tests_properties(delay_sample PROPERTIES LABELS "runtime;delay" TIMEOUT 600 RUN_SERIAL TRUE)
add_test(NAME delay_sweep COMMAND test_delay_sweep --gtest_filter=DelaySweep.Full)
set_tests_properties(delay_sweep PROPERTIES LABELS "long;delay" TIMEOUT 5400 RUN_SERIAL TRUE)
