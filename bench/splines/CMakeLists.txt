# swarm_bench_splines (issue 14): interpolation vs thesis §3.2 splines on every scenario.
add_executable(swarm_bench_splines splines_bench.cpp)
target_link_libraries(swarm_bench_splines PRIVATE swarm_plan swarm_dds swarm_cli CLI11::CLI11 nlohmann_json::nlohmann_json)

# Smoke test (label core, under a second): both constructions on headon2 and thesis_table41.
include(GoogleTest)
add_executable(test_bench_splines splines_bench_test.cpp)
target_link_libraries(test_bench_splines PRIVATE nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(test_bench_splines PRIVATE SWARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                      SWARM_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
add_dependencies(test_bench_splines swarm_bench_splines)
gtest_discover_tests(test_bench_splines PROPERTIES LABELS core DISCOVERY_TIMEOUT 60)
