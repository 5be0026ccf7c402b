# swarm_gridbench: grid planners on the MovingAI 3D benchmark, JSON output (issue 5).
add_executable(swarm_gridbench gridbench.cpp)
target_link_libraries(swarm_gridbench PRIVATE swarm_grid swarm_cli CLI11::CLI11 nlohmann_json::nlohmann_json)

# swarm_paperbench: the papers' comparison tables on maps built like theirs (issue 5).
add_executable(swarm_paperbench paperbench.cpp)
target_link_libraries(swarm_paperbench PRIVATE swarm_grid swarm_cli CLI11::CLI11 nlohmann_json::nlohmann_json)
