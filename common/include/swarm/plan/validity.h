#pragma once
/// The seam between in-flight replanning and the world it plans in (as OMPL's planners see the
/// world only through a StateValidityChecker): replanning asks these questions and nothing
/// else, so it can be tested against any world and never reaches into World's members.

#include <cstddef>
#include <optional>
#include <vector>

#include "swarm/core/types.h"
#include "swarm/plan/pipeline.h"
#include "swarm/spline/bspline.h"

namespace swarm::plan {

/// What replanning needs to know of the static world: every "free" means keeping the safety
/// distance from the static map. Implementations are read-only and deterministic.
class ValidityChecker {
 public:
  virtual ~ValidityChecker() = default;

  /// True when p lies inside the world's bounds.
  virtual bool inBounds(const Vec3& p) const = 0;
  /// True when p keeps the safety distance from the static map.
  virtual bool pointFree(const Vec3& p) const = 0;
  /// True when the whole segment a–b keeps the safety distance.
  virtual bool segmentFree(const Vec3& a, const Vec3& b) const = 0;
  /// True when the whole curve keeps the safety distance; otherwise the index of the first
  /// failing interval between consecutive `waypoint_times` goes to `failed_interval`.
  virtual bool curveFree(const spline::BSpline& curve, const std::vector<double>& waypoint_times,
                         std::size_t* failed_interval = nullptr) const = 0;
  /// plan::curveKeepsOut against the regions the routes keep out of (none by default): a curve
  /// fitted through `route` at `waypoint_times` does not bulge into a region its legs avoid.
  virtual bool curveKeepsOut(const spline::BSpline& curve, const std::vector<Vec3>& route,
                             const std::vector<double>& waypoint_times,
                             std::size_t* failed_interval = nullptr) const {
    (void)curve;
    (void)route;
    (void)waypoint_times;
    (void)failed_interval;
    return true;
  }
  /// A free, shortened route from `from` to `to` by the scenario's global planner (the detour
  /// query for a blocked route); nullopt when the planner finds none.
  virtual std::optional<std::vector<Vec3>> route(const Vec3& from, const Vec3& to) const = 0;
  /// route() for a vehicle that will leave `from` with velocity `velocity_mps` while flying
  /// `previous` (the route it replans): a planner that plans from the motion state (dynamic_jps)
  /// starts the route with the command its dynamic evaluation picks; by default route().
  virtual std::optional<std::vector<Vec3>> routeFrom(const Vec3& from, const Vec3& velocity_mps,
                                                     const Vec3& to,
                                                     const std::vector<Vec3>& previous) const {
    (void)velocity_mps;
    (void)previous;
    return route(from, to);
  }
  /// `waypoints` shortened so that every kept segment stays free (first and last kept).
  virtual std::vector<Vec3> shortened(const std::vector<Vec3>& waypoints) const = 0;
  /// Whether routeFrom's first leg is a motion command that must be flown as planned (both its
  /// ends kept by any shortening); by default routeFrom is route() and has none.
  virtual bool routeFromStartsWithCommand() const { return false; }
};

/// The ValidityChecker of a World: its clearance map at its safety distance, its global planner
/// (roadmap or grid) with the plan's query options. Holds a reference to the world, which must
/// outlive it (a static obstacle applied to the world is seen at once), and a copy of the options.
class WorldValidity final : public ValidityChecker {
 public:
  /// Checks against `world` with the tolerances and planner options of `plan`.
  WorldValidity(const World& world, const PlanOptions& plan) : world_(world), plan_(plan) {}

  bool inBounds(const Vec3& p) const override;
  bool pointFree(const Vec3& p) const override;
  bool segmentFree(const Vec3& a, const Vec3& b) const override;
  bool curveFree(const spline::BSpline& curve, const std::vector<double>& waypoint_times,
                 std::size_t* failed_interval = nullptr) const override;
  bool curveKeepsOut(const spline::BSpline& curve, const std::vector<Vec3>& route,
                     const std::vector<double>& waypoint_times,
                     std::size_t* failed_interval = nullptr) const override;
  std::optional<std::vector<Vec3>> route(const Vec3& from, const Vec3& to) const override;
  std::optional<std::vector<Vec3>> routeFrom(const Vec3& from, const Vec3& velocity_mps,
                                             const Vec3& to,
                                             const std::vector<Vec3>& previous) const override;
  /// shortenRoute: Alg. 3.1.1 as planVehicle runs it before launch (the thesis's >5 rule).
  std::vector<Vec3> shortened(const std::vector<Vec3>& waypoints) const override;
  /// True for dynamic_jps on its grid: its route starts with the chosen (v, ω) command.
  bool routeFromStartsWithCommand() const override;

 private:
  /// The grid planner's route, entering and leaving the grid through the nearest free voxel
  /// when `from` or `to` is free but lies in a blocked voxel.
  std::optional<std::vector<Vec3>> gridRoute(const Vec3& from, const Vec3& to) const;

  const World& world_;
  PlanOptions plan_;
};

}  // namespace swarm::plan
