/// In-flight replanning: splices keep the flown part and are C² at the splice; time scaling
/// keeps the path; detours and roadmap detours clear what they must.

#include <gtest/gtest.h>

#include "swarm/config/scenario.h"
#include "swarm/plan/replan.h"

namespace swarm::plan {
namespace {

constexpr const char* kHall = R"(
name: hall
bounds: {min: [0, 0, 0], max: [30, 12, 6]}
obstacles:
  - box: {min: [12, 0, 0], max: [14, 3, 6]}
obstacle_point_spacing_m: 0.2
vehicle_limits: {size_m: 0.3, v_max_mps: 1.0, a_max_mps2: 1.0, reaction_time_s: 0.1}
roadmap: {seed: 3, samples: 1500, k_neighbours: 10, max_edge_length_m: 5.0}
separation_m: 1.0
vehicles:
  - {id: 1, start: [2, 6, 3], goal: [28, 6, 3]}
)";

struct Replanning : ::testing::Test {
  Replanning()
      : scenario(config::parseScenario(kHall, "hall.yaml")),
        world(scenario),
        plan_options(planOptionsFor(scenario)) {
    VehiclePlan p = planVehicle(world, Vec3(2, 6, 3), Vec3(28, 6, 3), plan_options);
    EXPECT_EQ(p.status, PlanStatus::kOk);
    curve = *p.spline;
    route = p.waypoints;
    route_times = waypointTimes(curve);
  }

  ReplanInput input(double splice_s) const {
    ReplanInput in;
    in.current = &curve;
    in.start_sim_s = kStart;
    in.splice_time_s = splice_s;
    in.route = route;
    in.route_times = route_times;
    in.goal_m = Vec3(28, 6, 3);
    return in;
  }

  /// A sphere of the given radius moving in a straight line: position p0 at absolute time t0.
  conflict::Obstruction movingSphere(const Vec3& p0, const Vec3& v, double t0,
                                     double radius) const {
    const double horizon = 200.0;
    spline::BSpline line(1, {p0, Vec3(p0 + v * horizon)}, {0, 0, horizon, horizon});
    return conflict::makeObstruction(VehicleId(900), line, t0, radius + world.safetyDistance());
  }

  /// Checks C² continuity at the splice and that the head is the old curve.
  void expectSplicedFrom(const Replan& r) const {
    const double ts = r.splice_time_s;
    for (double t = curve.tBegin(); t < ts; t += 0.05) {
      EXPECT_LT((r.curve.eval(t) - curve.eval(t)).norm(), 1e-9) << t;
    }
    for (int k = 0; k <= 2; ++k) {
      const Vec3 before = r.curve.derivative(ts - 1e-7, k);
      const Vec3 after = r.curve.derivative(ts + 1e-7, k);
      EXPECT_LT((before - after).norm(), 1e-4) << "derivative " << k;
      EXPECT_LT((after - curve.derivative(ts, k)).norm(), 1e-4) << "derivative " << k;
    }
    const spline::BSpline tail = r.curve.tailFrom(ts);
    EXPECT_LE(tail.derivativeCurve().hullNormBound(), scenario.limits.v_max_mps * (1 + 1e-6));
    EXPECT_LE(tail.derivativeCurve().derivativeCurve().hullNormBound(),
              scenario.limits.a_max_mps2 * (1 + 1e-6));
    EXPECT_LT((r.curve.eval(r.curve.tEnd()) - Vec3(28, 6, 3)).norm(), 1e-6);
  }

  /// Largest distance from the new curve after the splice to the old curve's path.
  double geometryDeviation(const Replan& r) const {
    double worst = 0.0;
    for (double t = r.splice_time_s; t <= r.curve.tEnd(); t += 0.1) {
      double best = 1e9;
      for (double u = curve.tBegin(); u <= curve.tEnd(); u += 0.01) {
        best = std::min(best, (curve.eval(u) - r.curve.eval(t)).norm());
      }
      worst = std::max(worst, best);
    }
    return worst;
  }

  static constexpr double kStart = 1000.0;
  config::Scenario scenario;
  World world;
  PlanOptions plan_options;
  spline::BSpline curve;
  std::vector<Vec3> route;
  std::vector<double> route_times;
  ReplanOptions options;
};

TEST_F(Replanning, RetimingKeepsThePathAndIsSmoothAtTheSplice) {
  const double ts = 0.4 * curve.duration();
  const std::optional<Replan> r = retimed(input(ts), 2.0, world, plan_options, options);
  ASSERT_TRUE(r);
  expectSplicedFrom(*r);
  EXPECT_LT(geometryDeviation(*r), 0.02);
  EXPECT_GT(r->curve.tEnd() - ts, 1.5 * (curve.tEnd() - ts));
}

TEST_F(Replanning, CrossingObstacleIsPassedBySlowingDown) {
  // Crosses the straight path at x = 15 in y, reaching it just when the vehicle would.
  const double ts = 0.2 * curve.duration();
  double t_at_15 = 0;
  for (double t = 0; t < curve.tEnd(); t += 0.01) {
    if (curve.eval(t).x() >= 15.0) {
      t_at_15 = t;
      break;
    }
  }
  Threats threats;
  threats.moving.push_back(
      movingSphere(Vec3(15, 0.5, 3), Vec3(0, 0.5, 0), kStart + t_at_15 - 11.0, 0.3));
  std::string why;
  ASSERT_FALSE(trajectoryClear(curve, kStart, ts, threats, world, plan_options, &why));
  const std::optional<Replan> r = avoidMoving(input(ts), threats, world, plan_options, options);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->kind, ReplanKind::kTimeScaled) << r->note;
  EXPECT_TRUE(trajectoryClear(r->curve, kStart, ts, threats, world, plan_options, &why)) << why;
  expectSplicedFrom(*r);
  EXPECT_LT(geometryDeviation(*r), 0.02);
}

TEST_F(Replanning, HeadOnObstacleIsAvoidedByADetour) {
  // Comes along the path towards the vehicle: no slowing lets it pass.
  const double ts = 0.1 * curve.duration();
  Threats threats;
  threats.moving.push_back(movingSphere(Vec3(28, 6, 3), Vec3(-0.5, 0, 0), kStart + ts, 0.3));
  ASSERT_FALSE(trajectoryClear(curve, kStart, ts, threats, world, plan_options));
  const std::optional<Replan> r = avoidMoving(input(ts), threats, world, plan_options, options);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->kind, ReplanKind::kDetour) << r->note;
  std::string why;
  EXPECT_TRUE(trajectoryClear(r->curve, kStart, ts, threats, world, plan_options, &why)) << why;
  expectSplicedFrom(*r);
  EXPECT_GT(geometryDeviation(*r), 0.5);
}

TEST_F(Replanning, NewStaticObstacleGetsARoadmapDetour) {
  const double ts = 0.2 * curve.duration();
  const std::string before = world.digest();
  world.applyStaticObstacle(env::Sphere{Vec3(18, 6, 3), 1.0});
  EXPECT_NE(world.digest(), before);
  ASSERT_TRUE(routeBlocked(input(ts), world, plan_options));
  const std::optional<Replan> r = avoidStatic(input(ts), Threats{}, world, plan_options, options);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->kind, ReplanKind::kRoadmapDetour);
  std::string why;
  EXPECT_TRUE(trajectoryClear(r->curve, kStart, ts, Threats{}, world, plan_options, &why)) << why;
  expectSplicedFrom(*r);
}

TEST_F(Replanning, StopOnPathComesToRestOnThePath) {
  const double ts = 0.5 * curve.duration();
  const std::optional<Replan> r = stopOnPath(input(ts), world, plan_options, options);
  ASSERT_TRUE(r);
  const double te = r->curve.tEnd();
  EXPECT_LT(r->curve.derivative(te, 1).norm(), 1e-9);
  EXPECT_LT(geometryDeviation(*r), 0.02);
  for (int k = 0; k <= 2; ++k) {
    EXPECT_LT((r->curve.derivative(ts + 1e-7, k) - curve.derivative(ts, k)).norm(), 1e-4);
  }
}

TEST_F(Replanning, SameObstacleOnEveryVehicleGivesTheSameDigest) {
  World other(scenario);
  const env::Sphere s{Vec3(18, 6, 3), 1.0};
  const env::Box b{Vec3(5, 8, 0), Vec3(6, 9, 6)};
  world.applyStaticObstacle(s);
  world.applyStaticObstacle(b);
  other.applyStaticObstacle(b);
  other.applyStaticObstacle(s);
  EXPECT_EQ(world.digest(), other.digest());
}

}  // namespace
}  // namespace swarm::plan
