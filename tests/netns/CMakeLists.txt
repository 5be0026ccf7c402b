# The swarm across network namespaces (issue 6, "many hosts" and "packet loss"): real agent,
# monitor and discovery-server processes, one namespace each, UDP only. Needs root and
# `ip netns` (skipped otherwise); the multicast-blocked and loss modes need nftables.
# Label "netns"; the negative control and the loss sweep also carry "long".
set(swarm_netns_script ${CMAKE_CURRENT_SOURCE_DIR}/netns_swarm.sh)
set(swarm_netns_config ${PROJECT_SOURCE_DIR}/configs/scenarios/corridor5.yaml)

# Registers ctest NAME running the harness on DOMAIN with extra harness arguments.
function(swarm_netns_test name domain labels)
  add_test(NAME ${name}
           COMMAND bash ${swarm_netns_script} --bin $<TARGET_FILE_DIR:swarm_agent>
                   --config ${swarm_netns_config} --out ${CMAKE_CURRENT_BINARY_DIR}/${name}
                   --domain ${domain} ${ARGN})
  set_tests_properties(${name} PROPERTIES LABELS "${labels}" SKIP_RETURN_CODE 77 RUN_SERIAL TRUE
                                          TIMEOUT 240)
endfunction()

swarm_netns_test(netns_multicast 160 netns --mode multicast --timeout 90)
swarm_netns_test(netns_initial_peers 161 netns --mode initial_peers --timeout 90)
swarm_netns_test(netns_discovery_server 162 netns --mode discovery_server --timeout 90)

swarm_netns_test(netns_multicast_blocked_control 163 "netns;long" --mode multicast
                 --block-multicast --timeout 20)
set_tests_properties(netns_multicast_blocked_control PROPERTIES WILL_FAIL TRUE)

foreach(loss 10 30 50)
  math(EXPR domain "170 + ${loss} / 10")
  swarm_netns_test(netns_loss_${loss} ${domain} "netns;long" --mode multicast --loss ${loss}
                   --timeout 150)
endforeach()

# Partition and heal (issue 6): vehicles 1, 2 and 3, 4, 5 cannot hear each other from 7 s after
# the start (in flight) for 4 s; nothing may collide and all must arrive after healing.
swarm_netns_test(netns_partition 165 netns --mode multicast --partition 1,2:7:4 --timeout 120)
