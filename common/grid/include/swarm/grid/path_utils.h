#pragma once
/// World-space path operations on the occupancy grid: line of sight, shortcutting, turning
/// angles and clearance figures.

#include <vector>

#include "swarm/core/types.h"
#include "swarm/grid/distance_field.h"
#include "swarm/grid/occupancy_grid.h"

namespace swarm::grid {

/// True when every voxel the segment a→b passes through or touches is free, so (by the grid's
/// inflation margin) every point of it keeps d_safe from the obstacles. Conservative: samples
/// the segment every quarter voxel and tests every voxel overlapping the cube of half-side
/// one eighth voxel around each sample, which together cover the whole segment.
bool segmentFree(const OccupancyGrid& grid, const Vec3& a_m, const Vec3& b_m);

/// True when every segment of the polyline is free.
bool pathFree(const OccupancyGrid& grid, const std::vector<Vec3>& path_m);

/// Path reconstruction by connectivity (TDC-JPS paper §3.3): from each kept point, jump to the
/// farthest later point still in line of sight. Keeps both ends. Not the thesis's path
/// shortening (Alg. 3.1.1, roadmap::shortenWaypoints), which walks forward and keeps the point
/// before the first blocked segment: two papers, two algorithms.
std::vector<Vec3> shortcut(const OccupancyGrid& grid, const std::vector<Vec3>& path_m);

/// World centres of the voxels, the first and last replaced by the exact start and goal.
std::vector<Vec3> toWorld(const OccupancyGrid& grid, const std::vector<Voxel>& voxels,
                          const Vec3& start_m, const Vec3& goal_m);

/// Polyline length, metres.
double pathLength(const std::vector<Vec3>& path_m);
/// Largest turning angle between consecutive segments, radians (0 for ≤ 2 points).
double maxTurningAngle(const std::vector<Vec3>& path_m);
/// Smallest obstacle distance along the polyline (sampled every tenth voxel), metres, measured
/// in the distance field of the grid it was planned on.
double minClearance(const DistanceField& field, const std::vector<Vec3>& path_m,
                    double voxel_size_m);

}  // namespace swarm::grid
