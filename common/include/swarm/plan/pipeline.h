#pragma once
/// The single-vehicle planning pipeline: roadmap query → shortening → timed cubic B-spline.

#include <optional>
#include <vector>

#include "swarm/config/scenario.h"
#include "swarm/core/plan_status.h"
#include "swarm/grid/occupancy_grid.h"
#include "swarm/grid/planner.h"
#include "swarm/roadmap/query.h"
#include "swarm/spline/trajectory_fit.h"

namespace swarm::plan {

/// What every vehicle of a scenario shares: the clearance map, the seeded roadmap and, for a
/// grid planner, the inflated occupancy grid. Immutable once built except through
/// applyStaticObstacle(); not thread-safe to mutate.
class World {
 public:
  /// Samples obstacle surfaces, builds the KD-tree, the shared-seed roadmap (planner prm) or
  /// the occupancy grid (grid planners).
  explicit World(const config::Scenario& scenario, int threads = 1);
  ~World();
  World(World&&) noexcept;

  const env::ClearanceMap& map() const { return map_; }
  const roadmap::Roadmap& roadmap() const { return roadmap_; }
  const roadmap::NodeIndex& nodeIndex() const { return index_; }
  /// d_safe of the TDC-JPS paper for the scenario's vehicle limits.
  double safetyDistance() const { return d_safe_m_; }
  const Bounds& bounds() const { return bounds_; }
  /// Digest of what every vehicle must hold identically: the roadmap (prm) or the grid.
  const std::string& digest() const { return digest_; }
  /// The scenario's global planner.
  config::PlannerKind planner() const { return planner_; }
  /// The occupancy grid of a grid planner (nullptr for prm).
  const grid::OccupancyGrid* grid() const { return grid_.get(); }

  /// Adds a newly detected static obstacle: rebuilds the clearance map and removes the roadmap
  /// nodes and edges it blocks (thesis §3.4). Deterministic, so every vehicle stays identical.
  void applyStaticObstacle(const env::Shape& shape);

 private:
  config::PlannerKind planner_;
  Bounds bounds_;
  double spacing_m_;
  double d_safe_m_;
  env::ClearanceMap map_;
  roadmap::Roadmap roadmap_;
  roadmap::NodeIndex index_;
  std::unique_ptr<grid::OccupancyGrid> grid_;
  double voxel_size_m_;
  std::vector<env::Shape> shapes_;
  std::string digest_;
};

/// Options of one vehicle's plan.
struct PlanOptions {
  grid::GridPlannerOptions grid;  ///< options of the grid planners (papers' defaults)
  spline::FitOptions fit;
  roadmap::QueryOptions query;
  int max_densify_rounds = 40;  ///< midpoint insertions where the curve cuts a corner too close
  double curve_check_tolerance_m = 1e-3;
  /// How the control polygon is built: global interpolation, or the thesis's §3.2 pseudo-control
  /// points (in-flight splices interpolate in both: see replan.h).
  config::SplineConstruction spline = config::SplineConstruction::kInterpolation;
  /// Thesis spline only: uniform knots over this many seconds (the thesis's [0, 10]); 0: the
  /// shortest duration within the limits.
  double thesis_duration_s = 0.0;
};

/// A trajectory fitted through waypoints and the times it passes them.
struct FittedSpline {
  spline::BSpline curve;
  std::vector<double> waypoint_times;
};

/// Result of planning one vehicle.
struct VehiclePlan {
  PlanStatus status = PlanStatus::kNoPath;
  std::vector<Vec3> roadmap_waypoints;    ///< Dijkstra's path (start, nodes, goal)
  std::vector<std::uint32_t> node_ids;    ///< roadmap nodes of that path
  std::vector<Vec3> waypoints;            ///< after shortening and densification
  std::optional<spline::BSpline> spline;  ///< knots in seconds from the trajectory start
  std::vector<double> waypoint_times;     ///< when the spline passes each of `waypoints`
  int densified = 0;                      ///< midpoints inserted after failed curve checks
  std::size_t nodes_expanded = 0;
};

/// True when the whole curve keeps clearance ≥ d_safe_m. Steps in time by
/// (clearance − d_safe)/v̄ with v̄ the hull speed bound, so no obstacle is stepped over; returns
/// the index of the first waypoint interval that fails through `failed_interval`.
bool curveFree(const spline::BSpline& curve, const std::vector<double>& waypoint_times,
               const env::ClearanceMap& map, double d_safe_m, double tolerance_m,
               std::size_t* failed_interval = nullptr);

/// How far into a region its route keeps out of a curve may cut: this fraction of the radius
/// must stay clear. The regions carry a margin for the curve's deviation from its route
/// (agent::NegotiatorOptions::keep_out_margin, 1.25): 0.8 of the radius keeps the required
/// distance itself.
inline constexpr double kCurveKeepOutFraction = 0.8;
/// Arc spacing of curveKeepsOut's samples, metres: well inside any region's radius.
inline constexpr double kKeepOutSampleSpacingM = 0.05;

/// True when, on every interval between consecutive `waypoint_times` whose leg of `route` (the
/// waypoints the curve passes at those times) does not enter a keep-out region
/// (roadmap::entersKeepOut), the curve keeps kCurveKeepOutFraction of the region's radius (or
/// of the leg start's own distance, for a region the leg leaves) from its centre; otherwise
/// the first failing interval goes to `failed_interval`. A route planned around parked vehicles
/// can pass one at the region's edge while its curve bulges at a corner into the vehicle
/// (swarm64: a resume that timing could never clear). Legs that enter a region (a retimed old
/// path) are not held to it. Samples every `spacing_m` of arc at most.
bool curveKeepsOut(const spline::BSpline& curve, const std::vector<Vec3>& route,
                   const std::vector<double>& waypoint_times,
                   const std::vector<roadmap::KeepOut>& keep_out, double spacing_m,
                   std::size_t* failed_interval = nullptr);

/// The waypoint times of a spline built by interpolateWaypoints (the interpolation construction
/// and every in-flight splice): its knots without the pseudo knots and the clamped repetitions.
std::vector<double> waypointTimes(const spline::BSpline& s);

/// The timed spline through the waypoints by the options' construction (within the limits).
std::optional<FittedSpline> fitWaypoints(const std::vector<Vec3>& waypoints,
                                         const PlanOptions& options);

/// Fits the timed spline through waypoints and, where the curve comes closer than d_safe to an
/// obstacle, inserts the midpoint of that polyline interval and fits again (the polyline itself
/// is free, so the curve converges onto it). Returns nullopt when no safe curve was found;
/// counts the insertions in `densified`.
std::optional<FittedSpline> fitSafeSpline(std::vector<Vec3>& waypoints, const World& world,
                                          const PlanOptions& options, int* densified = nullptr);

/// Alg. 3.1.1 on the world's map at its safety distance and the query's keep-outs; with the
/// thesis's spline construction only on paths of more than five segments (the thesis's
/// trade-off). Before launch (planVehicle) and for in-flight detours (WorldValidity).
std::vector<Vec3> shortenRoute(const std::vector<Vec3>& waypoints, const World& world,
                               const PlanOptions& options);

/// Global plan (the scenario's planner), shorten and fit for one vehicle. With `via` points
/// the route is start → via → goal as given (an operator's route: no search, no shortening);
/// a segment of it closer than d_safe to an obstacle gives kNoPath.
VehiclePlan planVehicle(const World& world, const Vec3& start, const Vec3& goal,
                        const PlanOptions& options, const std::vector<Vec3>& via = {});

/// Plan options derived from the scenario's vehicle limits.
PlanOptions planOptionsFor(const config::Scenario& scenario);

}  // namespace swarm::plan
