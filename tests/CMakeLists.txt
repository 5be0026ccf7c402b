include(GoogleTest)

# One GoogleTest binary per unit of the core; label "core".
function(swarm_unit_test name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${ARGN} GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE SWARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             SWARM_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
  gtest_discover_tests(${name} PROPERTIES LABELS core DISCOVERY_TIMEOUT 60)
endfunction()

add_subdirectory(agent)
add_subdirectory(grid)
add_subdirectory(dds)

swarm_unit_test(test_bspline swarm_common)
swarm_unit_test(test_trajectory_timing swarm_common)
swarm_unit_test(test_thesis_spline swarm_common)
swarm_unit_test(test_clearance_map swarm_common)
swarm_unit_test(test_roadmap swarm_common)
swarm_unit_test(test_conflict swarm_common)
swarm_unit_test(test_scenario swarm_common)
swarm_unit_test(test_validate swarm_common)
swarm_unit_test(test_format swarm_common)
swarm_unit_test(test_obstacle_model swarm_common)
swarm_unit_test(test_obstacle_script swarm_common)
swarm_unit_test(test_flight_recorder swarm_monitor_core)
swarm_unit_test(test_plan_processes nlohmann_json::nlohmann_json)
add_dependencies(test_plan_processes swarm_agent)
swarm_unit_test(test_negotiation swarm_vehicle)
swarm_unit_test(test_replan swarm_plan)
swarm_unit_test(test_cli_runtime swarm_cli)
add_subdirectory(runtime)
add_subdirectory(report)
add_subdirectory(ros2)
add_subdirectory(netns)
add_subdirectory(fuzz)
add_subdirectory(security)
add_subdirectory(hostile)
add_subdirectory(interop)
add_subdirectory(delay)
# Last: it lists the test executables of the directories above.
add_subdirectory(sanitize)

add_test(NAME format_check COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/format_check.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(format_check PROPERTIES LABELS core)

# Map files (issue 16): OctoMap, point clouds, MovingAI voxel maps, and their scenario fields.
swarm_unit_test(test_maps swarm_common octomap_iface)
