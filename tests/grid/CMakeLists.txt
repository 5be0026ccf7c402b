# Grid planner tests (issue 5); label "grid", the full MovingAI run has label "long".
include(GoogleTest)
set(SWARM_MOVINGAI_DIR "${PROJECT_SOURCE_DIR}/tests/data/movingai3d/")

function(swarm_grid_test name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE swarm_grid GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE SWARM_MOVINGAI_DIR="${SWARM_MOVINGAI_DIR}")
  gtest_discover_tests(${name} PROPERTIES LABELS grid DISCOVERY_TIMEOUT 60)
endfunction()

swarm_grid_test(occupancy_grid_test)
swarm_grid_test(search_test)
swarm_grid_test(movingai_test)
swarm_grid_test(planner_test)

add_executable(movingai_full_test movingai_test.cpp)
target_link_libraries(movingai_full_test PRIVATE swarm_grid GTest::gtest_main)
target_compile_definitions(movingai_full_test PRIVATE SWARM_MOVINGAI_DIR="${SWARM_MOVINGAI_DIR}"
                                                      SWARM_MOVINGAI_FULL)
add_test(NAME movingai_full_test COMMAND movingai_full_test)
set_tests_properties(movingai_full_test PROPERTIES LABELS long TIMEOUT 7200)

# The runtime hook of dynamic JPS (plan::WorldValidity::routeFrom).
add_executable(dynamic_replan_test dynamic_replan_test.cpp)
target_link_libraries(dynamic_replan_test PRIVATE swarm_plan GTest::gtest_main)
gtest_discover_tests(dynamic_replan_test PROPERTIES LABELS grid DISCOVERY_TIMEOUT 60)
