#include "swarm/plan/pipeline.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "swarm/spline/thesis_spline.h"

namespace swarm::plan {

namespace {

roadmap::RoadmapOptions roadmapOptionsFor(const config::Scenario& s) {
  roadmap::RoadmapOptions o = s.roadmap;
  if (config::isGridPlanner(s.planner)) o.samples = 0;  // grid planners need no roadmap
  return o;
}

}  // namespace

World::World(const config::Scenario& s, int threads)
    : planner_(s.planner),
      bounds_(s.bounds),
      spacing_m_(s.obstacle_point_spacing_m),
      d_safe_m_(env::safetyDistance(s.limits)),
      map_(s.obstacles, s.obstacle_point_spacing_m),
      roadmap_(roadmap::buildRoadmap(s.bounds, map_, d_safe_m_, roadmapOptionsFor(s), threads)),
      index_(roadmap_.nodes),
      voxel_size_m_(s.grid.voxel_size_m),
      shapes_(s.obstacles) {
  if (config::isGridPlanner(planner_)) {
    grid_ = std::make_unique<grid::OccupancyGrid>(
        grid::OccupancyGrid::fromShapes(bounds_, shapes_, voxel_size_m_, d_safe_m_));
  }
  digest_ = grid_ ? grid_->digest() : roadmap_.digest();
}

World::~World() = default;
World::World(World&&) noexcept = default;

void World::applyStaticObstacle(const env::Shape& shape) {
  shapes_.push_back(shape);
  map_ = env::ClearanceMap(shapes_, spacing_m_);
  roadmap_.removeBlocked(map_, d_safe_m_);
  if (grid_) {
    *grid_ = grid::OccupancyGrid::fromShapes(bounds_, shapes_, voxel_size_m_, d_safe_m_);
  }
  digest_ = grid_ ? grid_->digest() : roadmap_.digest();
}

PlanOptions planOptionsFor(const config::Scenario& s) {
  PlanOptions o;
  o.fit.v_max_mps = s.limits.v_max_mps;
  o.fit.a_max_mps2 = s.limits.a_max_mps2;
  o.spline = s.trajectory.spline;
  o.thesis_duration_s = s.trajectory.duration_s;
  o.grid.dynamic_jps.v_max_mps = s.limits.v_max_mps;  // the hardware limits behind V
  o.grid.dynamic_jps.a_v_max_mps2 = s.limits.a_max_mps2;
  return o;
}

bool curveFree(const spline::BSpline& curve, const std::vector<double>& times,
               const env::ClearanceMap& map, double d_safe_m, double tolerance_m,
               std::size_t* failed_interval) {
  const double v_bound = std::max(curve.derivativeCurve().hullNormBound(), 1e-9);
  double t = curve.tBegin();
  while (true) {
    const double c = map.clearance(curve.eval(t));
    if (c < d_safe_m) {
      if (failed_interval) {
        const auto it = std::upper_bound(times.begin(), times.end(), t);
        const std::size_t i = static_cast<std::size_t>(std::max<long>(0, it - times.begin() - 1));
        *failed_interval = std::min(i, times.size() - 2);
      }
      return false;
    }
    if (t >= curve.tEnd()) return true;
    t = std::min(curve.tEnd(), t + std::max(tolerance_m, c - d_safe_m) / v_bound);
  }
}

bool curveKeepsOut(const spline::BSpline& curve, const std::vector<Vec3>& route,
                   const std::vector<double>& waypoint_times,
                   const std::vector<roadmap::KeepOut>& keep_out, double spacing_m,
                   std::size_t* failed_interval) {
  if (keep_out.empty()) return true;
  std::optional<double> v_bound;  // computed once a leg has a region to hold
  const std::size_t legs = std::min(route.size(), waypoint_times.size());
  std::vector<roadmap::KeepOut> held;
  for (std::size_t i = 0; i + 1 < legs; ++i) {
    const Vec3& a = route[i];
    const Vec3& b = route[i + 1];
    const double leg_m = (b - a).norm();
    held.clear();
    for (const roadmap::KeepOut& k : keep_out) {
      // A curve strays from its leg by less than the leg's length: farther regions are safe.
      if ((roadmap::closestOnSegment(a, b, k.centre_m) - k.centre_m).norm() >= k.radius_m + leg_m ||
          roadmap::entersKeepOut(a, b, k)) {
        continue;
      }
      held.push_back(
          {k.centre_m, kCurveKeepOutFraction * std::min(k.radius_m, (a - k.centre_m).norm())});
    }
    if (held.empty()) continue;
    if (!v_bound) v_bound = std::max(curve.derivativeCurve().hullNormBound(), 1e-9);
    const double t0 = waypoint_times[i];
    const double t1 = waypoint_times[i + 1];
    const double dt = spacing_m / *v_bound;
    for (double t = t0;; t = std::min(t1, t + dt)) {
      const Vec3 p = curve.eval(t);
      for (const roadmap::KeepOut& k : held) {
        if ((p - k.centre_m).norm() < k.radius_m) {
          if (failed_interval) *failed_interval = i;
          return false;
        }
      }
      if (t >= t1) break;
    }
  }
  return true;
}

std::vector<double> waypointTimes(const spline::BSpline& s) {
  const auto& U = s.knots();
  std::vector<double> t{U.front()};
  for (std::size_t i = 5; i + 5 < U.size(); ++i) t.push_back(U[i]);
  t.push_back(U.back());
  return t;
}

std::optional<FittedSpline> fitWaypoints(const std::vector<Vec3>& waypoints,
                                         const PlanOptions& options) {
  if (options.spline == config::SplineConstruction::kThesis) {
    std::optional<spline::BSpline> s = spline::fitThesisSpline(
        waypoints, options.fit, 0.0,
        options.thesis_duration_s > 0.0 ? std::optional<double>(options.thesis_duration_s)
                                        : std::nullopt);
    if (!s) return std::nullopt;
    std::vector<double> times = spline::thesisWaypointTimes(*s);
    return FittedSpline{std::move(*s), std::move(times)};
  }
  std::optional<spline::BSpline> s = spline::fitTimedSpline(waypoints, options.fit);
  if (!s) return std::nullopt;
  std::vector<double> times = waypointTimes(*s);
  return FittedSpline{std::move(*s), std::move(times)};
}

std::optional<FittedSpline> fitSafeSpline(std::vector<Vec3>& waypoints, const World& world,
                                          const PlanOptions& options, int* densified) {
  for (int round = 0; round <= options.max_densify_rounds; ++round) {
    std::optional<FittedSpline> s = fitWaypoints(waypoints, options);
    if (!s) return std::nullopt;
    std::size_t bad = 0;
    if (curveFree(s->curve, s->waypoint_times, world.map(), world.safetyDistance(),
                  options.curve_check_tolerance_m, &bad) &&
        curveKeepsOut(s->curve, waypoints, s->waypoint_times, options.query.keep_out,
                      kKeepOutSampleSpacingM, &bad)) {
      return s;
    }
    waypoints.insert(waypoints.begin() + static_cast<long>(bad) + 1,
                     (waypoints[bad] + waypoints[bad + 1]) / 2.0);
    if (densified) ++*densified;
  }
  return std::nullopt;
}

std::vector<Vec3> shortenRoute(const std::vector<Vec3>& waypoints, const World& world,
                               const PlanOptions& options) {
  const bool thesis = options.spline == config::SplineConstruction::kThesis;
  return roadmap::shortenPath(waypoints, world.map(), world.safetyDistance(),
                              options.query.keep_out,
                              roadmap::ShortenOptions{thesis ? roadmap::kThesisMinSegments : 0});
}

VehiclePlan planVehicle(const World& world, const Vec3& start, const Vec3& goal,
                        const PlanOptions& options, const std::vector<Vec3>& via) {
  VehiclePlan plan;
  const bool thesis = options.spline == config::SplineConstruction::kThesis;
  if (!via.empty()) {
    plan.roadmap_waypoints.push_back(start);
    plan.roadmap_waypoints.insert(plan.roadmap_waypoints.end(), via.begin(), via.end());
    plan.roadmap_waypoints.push_back(goal);
    for (std::size_t i = 0; i + 1 < plan.roadmap_waypoints.size(); ++i) {
      if (!world.map().segmentFree(plan.roadmap_waypoints[i], plan.roadmap_waypoints[i + 1],
                                   world.safetyDistance())) {
        plan.status = PlanStatus::kNoPath;
        return plan;
      }
    }
    plan.status = PlanStatus::kOk;
    plan.waypoints = thesis ? plan.roadmap_waypoints
                            : spline::withTimingWaypoints(plan.roadmap_waypoints, options.fit);
  } else {
    if (world.grid()) {
      const grid::GridPlanResult g =
          grid::planOnGrid(world.planner(), *world.grid(), start, goal, options.grid);
      plan.status = g.status;
      plan.nodes_expanded = g.stats.nodes_expanded;
      if (g.status != PlanStatus::kOk) return plan;
      plan.roadmap_waypoints = g.waypoints;
    } else {
      roadmap::QueryResult q =
          roadmap::queryPath(world.roadmap(), world.nodeIndex(), world.map(),
                             world.safetyDistance(), start, goal, options.query);
      plan.status = q.status;
      plan.nodes_expanded = q.nodes_expanded;
      if (q.status != PlanStatus::kOk) return plan;
      plan.roadmap_waypoints = q.waypoints;
      plan.node_ids = q.node_ids;
    }
    const std::vector<Vec3> shortened = shortenRoute(plan.roadmap_waypoints, world, options);
    // The thesis fits its construction to the shortened waypoints themselves; the interpolation
    // adds timing points on long segments so its speed profile can follow the limits.
    plan.waypoints = thesis ? shortened : spline::withTimingWaypoints(shortened, options.fit);
  }
  std::optional<FittedSpline> fitted =
      fitSafeSpline(plan.waypoints, world, options, &plan.densified);
  if (!fitted) {
    plan.status = PlanStatus::kSplineInfeasible;
    return plan;
  }
  plan.spline = std::move(fitted->curve);
  plan.waypoint_times = std::move(fitted->waypoint_times);
  return plan;
}

}  // namespace swarm::plan
