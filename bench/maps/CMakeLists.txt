add_executable(swarm_bench_maps map_bench.cpp)
target_link_libraries(swarm_bench_maps PRIVATE swarm_common CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(swarm_bench_maps PRIVATE SWARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
