#include "swarm/grid/planner.h"

#include <stdexcept>

#include "swarm/grid/distance_field.h"
#include "swarm/grid/path_utils.h"

namespace swarm::grid {

void GridPlannerOptions::validate() const {
  jps.validate();
  dynamic_jps.validate();
  tdc_jps.validate();
  risk.validate();
  mcts.validate();
}

const std::vector<config::PlannerKind>& gridPlanners() {
  static const std::vector<config::PlannerKind> kPlanners = [] {
    std::vector<config::PlannerKind> out;
    for (config::PlannerKind p : config::knownPlanners()) {
      if (config::isGridPlanner(p)) out.push_back(p);
    }
    return out;
  }();
  return kPlanners;
}

GridPlanResult planOnGrid(config::PlannerKind planner, const OccupancyGrid& grid, const Vec3& start,
                          const Vec3& goal, const GridPlannerOptions& options) {
  if (!config::isGridPlanner(planner)) {
    throw std::invalid_argument("planOnGrid: '" + std::string(config::toString(planner)) +
                                "' is not a grid planner");
  }
  options.validate();
  GridPlanResult out;
  const auto s = grid.voxelAt(start);
  const auto t = grid.voxelAt(goal);
  if (!s || grid.blocked(*s)) {
    out.status = PlanStatus::kStartInCollision;
    return out;
  }
  if (!t || grid.blocked(*t)) {
    out.status = PlanStatus::kGoalInCollision;
    return out;
  }
  if (planner == config::PlannerKind::kTdcJps) {
    const TdcJpsResult r = tdcJps(grid, start, goal, options.tdc_jps);
    out.status = r.search.status;
    out.stats.nodes_expanded = r.search.expansions;
    if (out.status == PlanStatus::kOk) out.waypoints = r.smoothed_m;
    return out;
  }
  SearchResult r;
  if (planner == config::PlannerKind::kAstar) {
    r = astar(grid, *s, *t);
  } else if (planner == config::PlannerKind::kJps) {
    r = jps(grid, *s, *t, options.jps);
  } else if (planner == config::PlannerKind::kDynamicJps) {
    r = jps(grid, *s, *t, options.dynamic_jps.jps, adaptivePriority(options.dynamic_jps));
  } else {
    const DistanceField field(grid);
    const RiskMap risk(grid, field, options.risk);
    if (planner == config::PlannerKind::kMcts) {
      r = mctsPlan(grid, risk, *s, *t, options.mcts);
    } else {
      r = riskSearch(grid, risk, *s, *t, planner == config::PlannerKind::kRiskAstar);
    }
  }
  out.status = r.status;
  out.stats.nodes_expanded = r.expansions;
  if (r.status == PlanStatus::kOk)
    out.waypoints = toWorld(grid, turningPoints(r.path), start, goal);
  return out;
}

GridPlanResult planOnGrid(config::PlannerKind planner, const OccupancyGrid& grid, const Vec3& start,
                          const Vec3& goal, const GridPlannerOptions& options,
                          const std::function<double()>& now_ms) {
  const double t0 = now_ms();
  GridPlanResult r = planOnGrid(planner, grid, start, goal, options);
  r.stats.time_ms = now_ms() - t0;
  return r;
}

}  // namespace swarm::grid
