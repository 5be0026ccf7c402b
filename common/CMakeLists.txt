# The algorithm core: planning, splines, conflicts, scenario options. No middleware here:
# swarm_forbid_dds fails the build on any Fast DDS include, and nothing links fastrtps.
add_library(swarm_common
  src/hash.cpp
  src/obstacles.cpp
  src/clearance_map.cpp
  src/bspline.cpp
  src/trajectory_fit.cpp
  src/time_scaling.cpp
  src/roadmap.cpp
  src/query.cpp
  src/conflict.cpp
  src/negotiation.cpp
  src/kinds.cpp
  src/scenario.cpp
  src/messages.cpp
  src/validate.cpp
  src/obstacle_model.cpp
  src/obstacle_script.cpp
)
target_include_directories(swarm_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(swarm_common PUBLIC Eigen3::Eigen PRIVATE nanoflann::nanoflann yaml-cpp Threads::Threads)
swarm_forbid_dds(swarm_common ${CMAKE_CURRENT_SOURCE_DIR}/include)

add_subdirectory(grid)
add_subdirectory(cli)

# The vehicle's planning pipeline: the global planner of the scenario (shared-seed PRM or a grid
# planner), shortening and the timed spline.
add_library(swarm_plan plan/pipeline.cpp plan/replan.cpp plan/validity.cpp)
target_link_libraries(swarm_plan PUBLIC swarm_common swarm_grid)
swarm_forbid_dds(swarm_plan ${CMAKE_CURRENT_SOURCE_DIR}/include/swarm/plan)
