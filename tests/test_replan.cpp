/// In-flight replanning: splices keep the flown part and are C² at the splice; time scaling
/// keeps the path; detours and roadmap detours clear what they must.

#include <gtest/gtest.h>

#include <optional>
#include <vector>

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
        plan_options(planOptionsFor(scenario)),
        validity(world, plan_options) {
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
  WorldValidity validity;
  spline::BSpline curve;
  std::vector<Vec3> route;
  std::vector<double> route_times;
  ReplanOptions options;
};

TEST_F(Replanning, RetimingKeepsThePathAndIsSmoothAtTheSplice) {
  const double ts = 0.4 * curve.duration();
  const ReplanResult res = retimed(input(ts), 2.0, validity, plan_options, options);
  ASSERT_EQ(res.status, ReplanStatus::kOk);
  const Replan* r = &res.replan;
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
  ASSERT_FALSE(trajectoryClear(curve, kStart, ts, threats, validity, &why));
  const ReplanResult res = avoidMoving(input(ts), threats, validity, plan_options, options);
  ASSERT_EQ(res.status, ReplanStatus::kOk);
  const Replan* r = &res.replan;
  EXPECT_EQ(r->kind, ReplanKind::kTimeScaled) << r->note;
  EXPECT_TRUE(trajectoryClear(r->curve, kStart, ts, threats, validity, &why)) << why;
  expectSplicedFrom(*r);
  EXPECT_LT(geometryDeviation(*r), 0.02);
}

TEST_F(Replanning, HeadOnObstacleIsAvoidedByADetour) {
  // Comes along the path towards the vehicle: no slowing lets it pass.
  const double ts = 0.1 * curve.duration();
  Threats threats;
  threats.moving.push_back(movingSphere(Vec3(28, 6, 3), Vec3(-0.5, 0, 0), kStart + ts, 0.3));
  ASSERT_FALSE(trajectoryClear(curve, kStart, ts, threats, validity));
  const ReplanResult res = avoidMoving(input(ts), threats, validity, plan_options, options);
  ASSERT_EQ(res.status, ReplanStatus::kOk);
  const Replan* r = &res.replan;
  EXPECT_EQ(r->kind, ReplanKind::kDetour) << r->note;
  std::string why;
  EXPECT_TRUE(trajectoryClear(r->curve, kStart, ts, threats, validity, &why)) << why;
  expectSplicedFrom(*r);
  EXPECT_GT(geometryDeviation(*r), 0.5);
}

TEST_F(Replanning, NewStaticObstacleGetsARoadmapDetour) {
  const double ts = 0.2 * curve.duration();
  const std::string before = world.digest();
  world.applyStaticObstacle(env::Sphere{Vec3(18, 6, 3), 1.0});
  EXPECT_NE(world.digest(), before);
  ASSERT_TRUE(routeBlocked(input(ts), validity));
  const ReplanResult res = avoidStatic(input(ts), Threats{}, validity, plan_options, options);
  ASSERT_EQ(res.status, ReplanStatus::kOk);
  const Replan* r = &res.replan;
  EXPECT_EQ(r->kind, ReplanKind::kRoadmapDetour);
  std::string why;
  EXPECT_TRUE(trajectoryClear(r->curve, kStart, ts, Threats{}, validity, &why)) << why;
  expectSplicedFrom(*r);
}

TEST_F(Replanning, StopOnPathComesToRestOnThePath) {
  const double ts = 0.5 * curve.duration();
  const ReplanResult res = stopOnPath(input(ts), validity, plan_options, options);
  ASSERT_EQ(res.status, ReplanStatus::kOk);
  const Replan* r = &res.replan;
  const double te = r->curve.tEnd();
  EXPECT_LT(r->curve.derivative(te, 1).norm(), 1e-9);
  EXPECT_LT(geometryDeviation(*r), 0.02);
  for (int k = 0; k <= 2; ++k) {
    EXPECT_LT((r->curve.derivative(ts + 1e-7, k) - curve.derivative(ts, k)).norm(), 1e-4);
  }
}

TEST_F(Replanning, NothingAheadOfTheEndIsRetimed) {
  const ReplanResult r = retimed(input(curve.tEnd() + 1.0), 2.0, validity, plan_options, options);
  EXPECT_EQ(r.status, ReplanStatus::kNothingAhead);
  EXPECT_FALSE(r.ok());
}

TEST_F(Replanning, ARouteOfOnePointCannotBeFitted) {
  const double ts = 0.3 * curve.duration();
  const ReplanResult r = spliceThrough(input(ts), {curve.eval(ts)}, {}, validity, plan_options);
  EXPECT_EQ(r.status, ReplanStatus::kLimitsUnreachable);
}

/// A world in which no curve is ever free (points and segments are): the splice cannot be
/// densified clear, which only a checker other than World's can show.
struct NoCurveIsFree final : ValidityChecker {
  bool inBounds(const Vec3&) const override { return true; }
  bool pointFree(const Vec3&) const override { return true; }
  bool segmentFree(const Vec3&, const Vec3&) const override { return true; }
  bool curveFree(const spline::BSpline&, const std::vector<double>&,
                 std::size_t* failed_interval) const override {
    if (failed_interval) *failed_interval = 0;
    return false;
  }
  std::optional<std::vector<Vec3>> route(const Vec3& from, const Vec3& to) const override {
    return std::vector<Vec3>{from, to};
  }
  std::vector<Vec3> shortened(const std::vector<Vec3>& w) const override { return w; }
};

TEST_F(Replanning, ASpliceThatNeverClearsTheMapSaysSo) {
  const ReplanResult r =
      retimed(input(0.4 * curve.duration()), 2.0, NoCurveIsFree{}, plan_options, options);
  EXPECT_EQ(r.status, ReplanStatus::kSpliceNotFree);
}

TEST_F(Replanning, AnObstructionOnTheVehicleLeavesNoClearDetour) {
  const double ts = 0.3 * curve.duration();
  Threats threats;
  threats.moving.push_back(movingSphere(curve.eval(ts), Vec3::Zero(), kStart, 3.0));
  const ReplanResult r = avoidMoving(input(ts), threats, validity, plan_options, options);
  EXPECT_EQ(r.status, ReplanStatus::kNoClearDetour);
  EXPECT_STREQ(toString(r.status), "no_clear_detour");
}

TEST_F(Replanning, AWallAcrossTheHallMakesTheRouteUnrepairable) {
  const double ts = 0.2 * curve.duration();
  world.applyStaticObstacle(env::Box{Vec3(20, 0, 0), Vec3(21, 12, 6)});
  ASSERT_TRUE(routeBlocked(input(ts), validity));
  const ReplanResult r = avoidStatic(input(ts), Threats{}, validity, plan_options, options);
  EXPECT_EQ(r.status, ReplanStatus::kRouteUnrepairable);
  const ReplanResult resume = resumeToGoal(input(ts), Threats{}, validity, plan_options, options);
  EXPECT_EQ(resume.status, ReplanStatus::kRouteUnrepairable);
}

TEST_F(Replanning, ADetourThatTimingCannotClearIsStillObstructed) {
  const double ts = 0.2 * curve.duration();
  world.applyStaticObstacle(env::Sphere{Vec3(18, 6, 3), 1.0});
  Threats threats;  // parked on the goal for longer than any slow-down lasts
  threats.moving.push_back(movingSphere(Vec3(28, 6, 3), Vec3::Zero(), kStart, 0.5));
  const ReplanResult r = avoidStatic(input(ts), threats, validity, plan_options, options);
  EXPECT_EQ(r.status, ReplanStatus::kStillObstructed);
}

TEST_F(Replanning, ResumingFromTheGoalIsAtGoal) {
  ReplanInput in = input(curve.tEnd() + 1.0);
  const ReplanResult r = resumeToGoal(in, Threats{}, validity, plan_options, options);
  EXPECT_EQ(r.status, ReplanStatus::kAtGoal);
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
