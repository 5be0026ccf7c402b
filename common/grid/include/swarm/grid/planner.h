#pragma once
/// One entry point for every grid planner, called by the planning pipeline (issue 5).

#include <functional>
#include <string>
#include <vector>

#include "swarm/config/kinds.h"
#include "swarm/core/plan_status.h"
#include "swarm/core/types.h"
#include "swarm/grid/dynamic_jps.h"
#include "swarm/grid/mcts.h"
#include "swarm/grid/occupancy_grid.h"
#include "swarm/grid/risk_map.h"
#include "swarm/grid/search.h"
#include "swarm/grid/tdc_jps.h"

namespace swarm::grid {

/// Search statistics of one query.
struct GridPlanStats {
  std::size_t nodes_expanded = 0;
  double time_ms = 0.0;  ///< measured only when planOnGrid is given a clock
};

/// Waypoints (world, start and goal included) with status and statistics.
struct GridPlanResult {
  PlanStatus status = PlanStatus::kNoPath;
  std::vector<Vec3> waypoints;
  GridPlanStats stats;
};

/// Options of every grid planner; each part is used by the planners named in its comment.
struct GridPlannerOptions {
  JpsOptions jps;                 ///< jps
  DynamicJpsOptions dynamic_jps;  ///< dynamic_jps
  TdcJpsOptions tdc_jps;          ///< tdc_jps
  RiskMapOptions risk;            ///< risk_dijkstra, risk_astar, mcts
  MctsOptions mcts;               ///< mcts (its seed makes the run reproducible)
  /// Throws std::invalid_argument naming the bad field and value.
  void validate() const;
};

/// The planners planOnGrid accepts: config::knownPlanners() that are grid planners.
const std::vector<config::PlannerKind>& gridPlanners();

/// Plans from start to goal on `grid` with one of astar, jps, dynamic_jps, tdc_jps,
/// risk_dijkstra, risk_astar, mcts. Waypoints run from `start` to `goal` through the voxel
/// path's turning points (tdc_jps: reconstructed, densified and smoothed as its paper does);
/// every point of them keeps d_safe from the obstacles the grid was built from.
/// kStartInCollision / kGoalInCollision when the voxel is blocked or outside the grid, kNoPath
/// when unreachable. Throws std::invalid_argument for a planner that is not a grid planner
/// (prm) or bad options.
GridPlanResult planOnGrid(config::PlannerKind planner, const OccupancyGrid& grid, const Vec3& start,
                          const Vec3& goal, const GridPlannerOptions& options = {});

/// Same, timing the query with `now_ms` (a monotonic clock in milliseconds, injected so the
/// algorithms never read one) into stats.time_ms.
GridPlanResult planOnGrid(config::PlannerKind planner, const OccupancyGrid& grid, const Vec3& start,
                          const Vec3& goal, const GridPlannerOptions& options,
                          const std::function<double()>& now_ms);

}  // namespace swarm::grid
