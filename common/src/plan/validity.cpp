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

bool WorldValidity::curveKeepsOut(const spline::BSpline& curve, const std::vector<Vec3>& route,
                                  const std::vector<double>& waypoint_times,
                                  std::size_t* failed_interval) const {
  return plan::curveKeepsOut(curve, route, waypoint_times, plan_.query.keep_out,
                             kKeepOutSampleSpacingM, failed_interval);
}

namespace {

/// Voxels searched around a point whose own voxel is blocked, per axis and side.
constexpr int kSnapRadiusVoxels = 3;

/// `p` itself when its voxel is free, else the centre of the nearest free voxel within
/// kSnapRadiusVoxels that a free segment reaches from p. A voxel is blocked when its centre is
/// too close to an obstacle, so a free point in flight (a splice point beside a new obstacle)
/// can lie in a blocked voxel; the grid search then starts from the free voxel next to it.
std::optional<Vec3> gridEntry(const grid::OccupancyGrid& grid, const WorldValidity& v,
                              const Vec3& p) {
  const std::optional<grid::Voxel> at = grid.voxelAt(p);
  if (at && !grid.blocked(*at)) return p;
  if (!at || !v.pointFree(p)) return std::nullopt;
  std::optional<Vec3> best;
  for (int dx = -kSnapRadiusVoxels; dx <= kSnapRadiusVoxels; ++dx) {
    for (int dy = -kSnapRadiusVoxels; dy <= kSnapRadiusVoxels; ++dy) {
      for (int dz = -kSnapRadiusVoxels; dz <= kSnapRadiusVoxels; ++dz) {
        const grid::Voxel n{at->x + dx, at->y + dy, at->z + dz};
        if (grid.blocked(n)) continue;
        const Vec3 c = grid.center(n);
        if ((!best || (c - p).norm() < (*best - p).norm()) && v.segmentFree(p, c)) best = c;
      }
    }
  }
  return best;
}

}  // namespace

std::optional<std::vector<Vec3>> WorldValidity::gridRoute(const Vec3& from, const Vec3& to) const {
  const std::optional<Vec3> a = gridEntry(*world_.grid(), *this, from);
  const std::optional<Vec3> b = gridEntry(*world_.grid(), *this, to);
  if (!a || !b) return std::nullopt;
  const grid::GridPlanResult g =
      grid::planOnGrid(world_.planner(), *world_.grid(), *a, *b, plan_.grid);
  if (g.status != PlanStatus::kOk) return std::nullopt;
  std::vector<Vec3> w = g.waypoints;
  if (*a != from) w.insert(w.begin(), from);
  if (*b != to) w.push_back(to);
  return w;
}

std::optional<std::vector<Vec3>> WorldValidity::route(const Vec3& from, const Vec3& to) const {
  std::vector<Vec3> w;
  if (world_.grid()) {
    const std::optional<std::vector<Vec3>> g = gridRoute(from, to);
    if (!g) return std::nullopt;
    w = *g;
  } else {
    const roadmap::QueryResult q =
        roadmap::queryPath(world_.roadmap(), world_.nodeIndex(), world_.map(),
                           world_.safetyDistance(), from, to, plan_.query);
    if (q.status != PlanStatus::kOk) return std::nullopt;
    w = q.waypoints;
  }
  return shortened(w);
}

bool WorldValidity::routeFromStartsWithCommand() const {
  return world_.grid() && world_.planner() == config::PlannerKind::kDynamicJps;
}

std::optional<std::vector<Vec3>> WorldValidity::routeFrom(const Vec3& from,
                                                          const Vec3& velocity_mps, const Vec3& to,
                                                          const std::vector<Vec3>& previous) const {
  if (!routeFromStartsWithCommand()) return route(from, to);
  const std::optional<Vec3> a = gridEntry(*world_.grid(), *this, from);
  const std::optional<Vec3> b = gridEntry(*world_.grid(), *this, to);
  if (!a || !b) return std::nullopt;
  const grid::DynamicReplan r =
      grid::replanDynamicJps(*world_.grid(), grid::motionStateFrom(*a, velocity_mps), *b, previous,
                             plan_.grid.dynamic_jps);
  if (r.search.status != PlanStatus::kOk) return std::nullopt;
  std::vector<Vec3> found = r.waypoints_m;
  if (*b != to) found.push_back(to);
  std::vector<Vec3> w;
  if (*a != from) w.push_back(from);
  // Keep the chosen command's end point; shorten what follows it (all of it without a command).
  const auto kept = found.begin() + (r.command_found ? 1 : 0);
  w.insert(w.end(), found.begin(), kept);
  const std::vector<Vec3> rest = shortened(std::vector<Vec3>(kept, found.end()));
  w.insert(w.end(), rest.begin(), rest.end());
  return w;
}

std::vector<Vec3> WorldValidity::shortened(const std::vector<Vec3>& waypoints) const {
  return shortenRoute(waypoints, world_, plan_);
}

}  // namespace swarm::plan
