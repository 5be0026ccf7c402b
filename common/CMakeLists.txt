# The algorithm core: planning, splines, conflicts, scenario options. No middleware here:
# swarm_forbid_dds fails the build on any Fast DDS include, and nothing links fastrtps.
# Sources sit in src/<module>/ as their headers do in include/swarm/<module>/.
add_library(swarm_common
  src/config/kinds.cpp
  src/config/scenario.cpp
  src/conflict/conflict.cpp
  src/conflict/negotiation.cpp
  src/core/hash.cpp
  src/env/clearance_map.cpp
  src/env/obstacle_model.cpp
  src/env/obstacle_script.cpp
  src/env/obstacles.cpp
  src/maps/cell_grid.cpp
  src/maps/octomap_reader.cpp
  src/maps/point_cloud_reader.cpp
  src/maps/voxel_map_reader.cpp
  src/msg/messages.cpp
  src/msg/validate.cpp
  src/roadmap/query.cpp
  src/roadmap/roadmap.cpp
  src/spline/bspline.cpp
  src/spline/time_scaling.cpp
  src/spline/thesis_spline.cpp
  src/spline/trajectory_fit.cpp
)
# src/env holds kd_tree.h, the private KD-tree shared by the clearance map and the roadmap.
target_include_directories(swarm_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                        PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src/env)
target_link_libraries(swarm_common PUBLIC Eigen3::Eigen PRIVATE nanoflann::nanoflann yaml-cpp octomap_iface Threads::Threads)
swarm_forbid_dds(swarm_common ${CMAKE_CURRENT_SOURCE_DIR}/include)

add_subdirectory(grid)
add_subdirectory(cli)

# The vehicle's planning pipeline: the global planner of the scenario (shared-seed PRM or a grid
# planner), shortening and the timed spline.
add_library(swarm_plan src/plan/pipeline.cpp src/plan/replan.cpp src/plan/validity.cpp)
target_link_libraries(swarm_plan PUBLIC swarm_common swarm_grid)
swarm_forbid_dds(swarm_plan ${CMAKE_CURRENT_SOURCE_DIR}/include/swarm/plan)
