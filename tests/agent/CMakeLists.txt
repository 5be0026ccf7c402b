# One test file per part of the vehicle (agent/include/swarm/agent/*.h); label "core".
foreach(name test_clock_offset test_rejoin_policy test_peer_health test_launch_agreement
             test_obstacle_tracker test_flight_supervisor test_membership test_peer_obstructions
             test_state_beacon test_negotiator test_swarm_simulation)
  swarm_unit_test(${name} swarm_vehicle)
endforeach()
# The in-process delay test flies the real-process sweep's corridor5 variants.
target_include_directories(test_swarm_simulation PRIVATE ${PROJECT_SOURCE_DIR}/tests/delay)
target_link_libraries(test_swarm_simulation PRIVATE yaml-cpp)
