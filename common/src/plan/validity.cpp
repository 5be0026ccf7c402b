#include "swarm/plan/validity.h"

namespace swarm::plan {

bool WorldValidity::inBounds(const Vec3& p) const {
  const Bounds& b = world_.bounds();
  return (p.array() >= b.min_m.array()).all() && (p.array() <= b.max_m.array()).all();
}

bool WorldValidity::pointFree(const Vec3& p) const {
  return world_.map().isFree(p, world_.safetyDistance());
}

bool WorldValidity::segmentFree(const Vec3& a, const Vec3& b) const {
  return world_.map().segmentFree(a, b, world_.safetyDistance());
}

bool WorldValidity::curveFree(const spline::BSpline& curve,
                              const std::vector<double>& waypoint_times,
                              std::size_t* failed_interval) const {
  return plan::curveFree(curve, waypoint_times, world_.map(), world_.safetyDistance(),
                         plan_.curve_check_tolerance_m, failed_interval);
}

std::optional<std::vector<Vec3>> WorldValidity::route(const Vec3& from, const Vec3& to) const {
  std::vector<Vec3> w;
  if (world_.grid()) {
    const grid::GridPlanResult g =
        grid::planOnGrid(world_.planner(), *world_.grid(), from, to, plan_.grid);
    if (g.status != PlanStatus::kOk) return std::nullopt;
    w = g.waypoints;
  } else {
    const roadmap::QueryResult q =
        roadmap::queryPath(world_.roadmap(), world_.nodeIndex(), world_.map(),
                           world_.safetyDistance(), from, to, plan_.query);
    if (q.status != PlanStatus::kOk) return std::nullopt;
    w = q.waypoints;
  }
  return shortened(w);
}

std::vector<Vec3> WorldValidity::shortened(const std::vector<Vec3>& waypoints) const {
  return roadmap::shortenPath(waypoints, world_.map(), world_.safetyDistance(),
                              plan_.query.keep_out);
}

}  // namespace swarm::plan
