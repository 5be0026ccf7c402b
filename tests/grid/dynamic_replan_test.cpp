/// The runtime's hook of dynamic JPS: in-flight replanning asks WorldValidity::routeFrom, which
/// plans from the vehicle's motion state when the scenario's planner is dynamic_jps.

#include <gtest/gtest.h>

#include <algorithm>
#include <optional>
#include <string>
#include <vector>

#include "swarm/config/scenario.h"
#include "swarm/plan/pipeline.h"
#include "swarm/plan/replan.h"
#include "swarm/plan/validity.h"

namespace swarm::plan {
namespace {

config::Scenario scenarioWith(const std::string& planner) {
  return config::parseScenario(R"(name: wall_)" + planner + R"(
bounds: {min: [0, 0, 0], max: [20, 12, 6]}
obstacles:
  - box: {min: [9, 0, 0], max: [10, 8, 6]}
obstacle_point_spacing_m: 0.2
vehicle_limits: {size_m: 0.3, v_max_mps: 1.0, a_max_mps2: 1.0, reaction_time_s: 0.1}
roadmap: {seed: 42, samples: 500, k_neighbours: 10, max_edge_length_m: 5.0}
separation_m: 1.0
planner: )" + planner + R"(
grid: {voxel_size_m: 0.5}
vehicles:
  - {id: 1, start: [2, 4, 3], goal: [18, 4, 3]}
)",
                               "dynamic_replan_test");
}

TEST(DynamicJpsHook, RouteFromStartsWithTheChosenCommandAndStaysFree) {
  const config::Scenario s = scenarioWith("dynamic_jps");
  const World world(s);
  const PlanOptions options = planOptionsFor(s);
  EXPECT_DOUBLE_EQ(options.grid.dynamic_jps.v_max_mps, 1.0);
  const WorldValidity validity(world, options);
  const Vec3 from(3, 4, 3), velocity(0.9, 0, 0), to(18, 4, 3);
  const std::vector<Vec3> previous{from, Vec3(18, 4, 3)};  // straight through the wall
  const auto route = validity.routeFrom(from, velocity, to, previous);
  ASSERT_TRUE(route);
  ASSERT_GE(route->size(), 3u);
  EXPECT_EQ(route->front(), from);
  EXPECT_EQ(route->back(), to);
  // The second point is where one horizon (1 s) of a command from the window takes the vehicle:
  // at most (0.9 + a·Δt)·1 s = 1 m away, ahead (x grows) as it was flying.
  const Vec3 step = (*route)[1] - from;
  EXPECT_LE(step.norm(), 1.0 + 1e-9);
  EXPECT_GT(step.x(), 0.5);
  for (std::size_t i = 0; i + 1 < route->size(); ++i) {
    EXPECT_TRUE(validity.segmentFree((*route)[i], (*route)[i + 1])) << i;
  }
}

TEST(DynamicJpsHook, AvoidStaticDetoursWithDynamicJps) {
  const config::Scenario s = scenarioWith("dynamic_jps");
  World world(s);
  const PlanOptions options = planOptionsFor(s);
  const Vec3 start(2, 10, 3), goal(18, 10, 3);  // north of the wall, in the open
  const VehiclePlan p = planVehicle(world, start, goal, options);
  ASSERT_EQ(p.status, PlanStatus::kOk);
  ReplanInput in;
  in.current = &*p.spline;
  in.splice_time_s = 4.0;  // under way at about 0.9 m/s
  in.route = p.waypoints;
  in.route_times = waypointTimes(*p.spline);
  in.goal_m = goal;
  // A pillar appears across the route ahead.
  world.applyStaticObstacle(env::Box{Vec3(14, 9, 0), Vec3(15, 12, 6)});
  const WorldValidity validity(world, options);
  ASSERT_TRUE(routeBlocked(in, validity));
  const ReplanResult r = avoidStatic(in, Threats{}, validity, options, ReplanOptions{});
  ASSERT_TRUE(r.ok()) << toString(r.status);
  EXPECT_FALSE(routeBlocked(
      ReplanInput{
          &r.replan.curve, 0.0, in.splice_time_s, r.replan.route, r.replan.route_times, goal, {}},
      validity));
  for (std::size_t i = 0; i + 1 < r.replan.route.size(); ++i) {
    EXPECT_TRUE(validity.segmentFree(r.replan.route[i], r.replan.route[i + 1])) << i;
  }
}

/// A WorldValidity that keeps what its last routeFrom returned: the detour whose first leg is
/// the command dynamic JPS chose.
struct RecordingValidity final : ValidityChecker {
  explicit RecordingValidity(const WorldValidity& inner) : inner(inner) {}
  bool inBounds(const Vec3& p) const override { return inner.inBounds(p); }
  bool pointFree(const Vec3& p) const override { return inner.pointFree(p); }
  bool segmentFree(const Vec3& a, const Vec3& b) const override { return inner.segmentFree(a, b); }
  bool curveFree(const spline::BSpline& curve, const std::vector<double>& waypoint_times,
                 std::size_t* failed_interval) const override {
    return inner.curveFree(curve, waypoint_times, failed_interval);
  }
  bool curveKeepsOut(const spline::BSpline& curve, const std::vector<Vec3>& route,
                     const std::vector<double>& waypoint_times,
                     std::size_t* failed_interval) const override {
    return inner.curveKeepsOut(curve, route, waypoint_times, failed_interval);
  }
  std::optional<std::vector<Vec3>> route(const Vec3& from, const Vec3& to) const override {
    return inner.route(from, to);
  }
  std::optional<std::vector<Vec3>> routeFrom(const Vec3& from, const Vec3& velocity_mps,
                                             const Vec3& to,
                                             const std::vector<Vec3>& previous) const override {
    detour = inner.routeFrom(from, velocity_mps, to, previous);
    return detour;
  }
  std::vector<Vec3> shortened(const std::vector<Vec3>& waypoints) const override {
    return inner.shortened(waypoints);
  }
  bool routeFromStartsWithCommand() const override { return inner.routeFromStartsWithCommand(); }
  const WorldValidity& inner;
  mutable std::optional<std::vector<Vec3>> detour;
};

/// The in-flight detour flies dynamic JPS's chosen command: its start (where the vehicle leaves
/// with the velocity the window was built around) and its end (the (v, ω) motion's end) stay in
/// the route, one after the other, and the new curve passes both. Here the straight segment
/// from the splice point to the point after the command's end is free, so shortening the whole
/// route would drop the command's end.
TEST(DynamicJpsHook, AvoidStaticKeepsTheChosenCommandsEndPoint) {
  const config::Scenario s = scenarioWith("dynamic_jps");
  World world(s);
  const PlanOptions options = planOptionsFor(s);
  const Vec3 start(2, 10, 3), goal(18, 10, 3);
  const VehiclePlan p = planVehicle(world, start, goal, options);
  ASSERT_EQ(p.status, PlanStatus::kOk);
  ReplanInput in;
  in.current = &*p.spline;
  in.splice_time_s = 4.0;
  in.route = p.waypoints;
  in.route_times = waypointTimes(*p.spline);
  in.goal_m = goal;
  world.applyStaticObstacle(env::Box{Vec3(14, 9, 0), Vec3(15, 12, 6)});
  const WorldValidity world_validity(world, options);
  const RecordingValidity validity(world_validity);
  ASSERT_TRUE(routeBlocked(in, validity));
  const ReplanResult r = avoidStatic(in, Threats{}, validity, options, ReplanOptions{});
  ASSERT_TRUE(r.ok()) << toString(r.status);
  ASSERT_TRUE(validity.detour);
  const std::vector<Vec3>& detour = *validity.detour;
  ASSERT_GE(detour.size(), 3u);
  const Vec3 command_start = detour[0], command_end = detour[1];
  // Without keeping it, shortening would skip the command's end.
  ASSERT_TRUE(validity.segmentFree(command_start, detour[2]));
  const std::vector<Vec3>& route = r.replan.route;
  const auto at = std::find(route.begin(), route.end(), command_start);
  ASSERT_NE(at, route.end());
  ASSERT_NE(at + 1, route.end());
  EXPECT_EQ(*(at + 1), command_end);
  const std::size_t i = static_cast<std::size_t>(at + 1 - route.begin());
  ASSERT_LT(i, r.replan.route_times.size());
  EXPECT_LT((r.replan.curve.eval(r.replan.route_times[i]) - command_end).norm(), 1e-6);
}

TEST(DynamicJpsHook, OtherPlannersIgnoreTheMotionState) {
  const config::Scenario s = scenarioWith("jps");
  const World world(s);
  const WorldValidity validity(world, planOptionsFor(s));
  const Vec3 from(3, 4, 3), to(18, 4, 3);
  EXPECT_EQ(validity.routeFrom(from, Vec3(0.9, 0, 0), to, {from, to}), validity.route(from, to));
}

}  // namespace
}  // namespace swarm::plan
