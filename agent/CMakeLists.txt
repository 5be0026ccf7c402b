# Vehicle decision logic: no middleware (checked), talks through agent::Transport.
add_library(swarm_vehicle
  src/clock_offset.cpp
  src/flight_supervisor.cpp
  src/in_memory_bus.cpp
  src/launch_agreement.cpp
  src/membership.cpp
  src/negotiator.cpp
  src/obstacle_tracker.cpp
  src/peer_health.cpp
  src/peer_obstructions.cpp
  src/peer_table.cpp
  src/rejoin_policy.cpp
  src/state_beacon.cpp
  src/swarm_simulation.cpp
  src/vehicle.cpp
)
target_include_directories(swarm_vehicle PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(swarm_vehicle PUBLIC swarm_plan)
swarm_forbid_dds(swarm_vehicle ${CMAKE_CURRENT_SOURCE_DIR}/include/swarm/agent)

add_subdirectory(dds)

# Process wiring shared by the executables: scenario network section → DDS options.
add_library(swarm_runtime src/network.cpp)
target_link_libraries(swarm_runtime PUBLIC swarm_vehicle swarm_dds swarm_cli)

add_executable(swarm_agent src/main.cpp src/plan_json.cpp)
target_link_libraries(swarm_agent PRIVATE swarm_runtime nlohmann_json::nlohmann_json)
