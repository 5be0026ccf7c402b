/// In-flight replanning: splices keep the flown part and are C² at the splice; time scaling
/// keeps the path; detours and roadmap detours clear what they must.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <utility>
#include <vector>

#include "swarm/config/scenario.h"
#include "swarm/msg/validate.h"
#include "swarm/plan/replan.h"

namespace swarm::plan {
namespace {

/// Largest distance of a retimed curve from the old curve's path (docs/architecture.md).
constexpr double kRetimeDeviationBoundM = 0.01;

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

  /// Checks C² continuity at the splice, that the head is the old curve and that the tail keeps
  /// the limits and ends at `end` (the goal unless told otherwise).
  void expectSplicedFrom(const Replan& r, const Vec3& end = Vec3(28, 6, 3)) const {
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
    EXPECT_LT((r.curve.eval(r.curve.tEnd()) - end).norm(), 1e-6);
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

  /// Largest distance from the new curve after the splice to the old curve's path, to a tenth of
  /// a millimetre: the new curve every 0.05 s, each point's nearest old-curve sample (every
  /// 0.02 s) refined by a ternary search between the neighbouring samples.
  double preciseDeviation(const Replan& r) const {
    double worst = 0.0;
    for (double t = r.splice_time_s; t <= r.curve.tEnd(); t += 0.05) {
      const Vec3 p = r.curve.eval(t);
      double best_u = curve.tBegin(), best = 1e9;
      for (double u = curve.tBegin(); u <= curve.tEnd(); u += 0.02) {
        const double d = (curve.eval(u) - p).norm();
        if (d < best) {
          best = d;
          best_u = u;
        }
      }
      double lo = std::max(curve.tBegin(), best_u - 0.02);
      double hi = std::min(curve.tEnd(), best_u + 0.02);
      for (int i = 0; i < 60; ++i) {
        const double a = lo + (hi - lo) / 3.0, b = hi - (hi - lo) / 3.0;
        if ((curve.eval(a) - p).norm() < (curve.eval(b) - p).norm()) {
          hi = b;
        } else {
          lo = a;
        }
      }
      worst = std::max(worst, std::min(best, (curve.eval(0.5 * (lo + hi)) - p).norm()));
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

/// Distance from p to the polyline, and the polyline's nearest point.
std::pair<double, Vec3> toPolyline(const Vec3& p, const std::vector<Vec3>& w) {
  std::pair<double, Vec3> best{1e300, w.front()};
  for (std::size_t i = 0; i + 1 < w.size(); ++i) {
    const Vec3 ab = w[i + 1] - w[i];
    const double u = std::clamp((p - w[i]).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
    const Vec3 q = w[i] + u * ab;
    if ((p - q).norm() < best.first) best = {(p - q).norm(), q};
  }
  return best;
}

/// A route that passes a parked vehicle's region at its edge, round a corner where its curve
/// bulges into the region (swarm64: a resume that timing could never clear): the curve is
/// refused, and densifying pulls it onto its route, out of the region.
TEST_F(Replanning, ACurveMayNotBulgeIntoARegionItsRouteKeepsOutOf) {
  const std::vector<Vec3> corner{Vec3(2, 6, 3), Vec3(8, 6, 3), Vec3(7, 10, 3)};
  const std::optional<FittedSpline> fit = fitWaypoints(corner, plan_options);
  ASSERT_TRUE(fit);
  std::pair<double, Vec3> widest{0.0, Vec3::Zero()};
  Vec3 bulge = Vec3::Zero();
  for (double t = fit->curve.tBegin(); t < fit->curve.tEnd(); t += 0.01) {
    const Vec3 p = fit->curve.eval(t);
    const std::pair<double, Vec3> d = toPolyline(p, corner);
    if (d.first > widest.first) {
      widest = d;
      bulge = p;
    }
  }
  const double delta = widest.first;
  ASSERT_GT(delta, 0.05);
  // A region the route keeps out of (its edge 1 cm beyond the polyline's nearest point), that
  // the bulge enters by more than the curve's allowance.
  const double r = 2.0 * delta;
  const Vec3 away = (bulge - widest.second) / delta;
  const roadmap::KeepOut region{widest.second + away * (r + 0.01), r};
  for (std::size_t i = 0; i + 1 < corner.size(); ++i) {
    ASSERT_FALSE(roadmap::entersKeepOut(corner[i], corner[i + 1], {region}));
  }
  ASSERT_LT((bulge - region.centre_m).norm(), kCurveKeepOutFraction * r);
  std::size_t bad = 99;
  EXPECT_FALSE(curveKeepsOut(fit->curve, corner, fit->waypoint_times, {region},
                             kKeepOutSampleSpacingM, &bad));
  EXPECT_LT(bad, corner.size() - 1);
  // A region the route itself runs through (a retimed old path) holds no curve to it.
  const roadmap::KeepOut on_route{Vec3(5, 6, 3), 0.5};
  EXPECT_TRUE(
      curveKeepsOut(fit->curve, corner, fit->waypoint_times, {on_route}, kKeepOutSampleSpacingM));
  PlanOptions around = plan_options;
  around.query.keep_out = {region};
  int densified = 0;
  std::vector<Vec3> densifying = corner;
  const std::optional<FittedSpline> safe = fitSafeSpline(densifying, world, around, &densified);
  ASSERT_TRUE(safe);
  EXPECT_GT(densified, 0);
  EXPECT_TRUE(curveKeepsOut(safe->curve, densifying, safe->waypoint_times, {region},
                            kKeepOutSampleSpacingM));
  // Through the in-flight seam too: the world's validity holds its curves to its query's regions.
  EXPECT_FALSE(WorldValidity(world, around).curveKeepsOut(fit->curve, corner, fit->waypoint_times));
}

TEST_F(Replanning, ThesisModeShortensInFlightOnlyPathsOfMoreThanFiveSegments) {
  // Alg. 3.1.1's rule, as planVehicle applies it before launch: a free straight line of five
  // segments is kept as it is in thesis mode, shortened to its ends otherwise; six are shortened.
  PlanOptions thesis_options = plan_options;
  thesis_options.spline = config::SplineConstruction::kThesis;
  const WorldValidity thesis(world, thesis_options);
  std::vector<Vec3> line;
  for (int i = 0; i <= 5; ++i) line.push_back(Vec3(2.0 + 1.5 * i, 6, 3));
  EXPECT_EQ(thesis.shortened(line), line);
  EXPECT_EQ(validity.shortened(line), (std::vector<Vec3>{line.front(), line.back()}));
  line.push_back(Vec3(11, 6, 3));
  EXPECT_EQ(thesis.shortened(line), (std::vector<Vec3>{line.front(), line.back()}));
}

/// An operator's route: start → via → goal as given, through every via point, in both spline
/// constructions; a leg through an obstacle is refused.
TEST_F(Replanning, ViaRouteIsFlownAsGivenAndABlockedLegIsRefused) {
  const std::vector<Vec3> via{Vec3(8, 9, 3), Vec3(20, 9, 3)};
  for (config::SplineConstruction c :
       {config::SplineConstruction::kInterpolation, config::SplineConstruction::kThesis}) {
    PlanOptions o = plan_options;
    o.spline = c;
    const VehiclePlan p = planVehicle(world, Vec3(2, 6, 3), Vec3(28, 6, 3), o, via);
    ASSERT_EQ(p.status, PlanStatus::kOk) << config::toString(c);
    ASSERT_EQ(p.waypoint_times.size(), p.waypoints.size());
    for (const Vec3& v : via) {
      const auto at = std::find(p.waypoints.begin(), p.waypoints.end(), v);
      ASSERT_NE(at, p.waypoints.end()) << config::toString(c);
      const double t = p.waypoint_times[static_cast<std::size_t>(at - p.waypoints.begin())];
      EXPECT_LT((p.spline->eval(t) - v).norm(), 1e-6) << config::toString(c);
    }
  }
  const VehiclePlan blocked = planVehicle(world, Vec3(2, 6, 3), Vec3(28, 6, 3), plan_options,
                                          {Vec3(10, 1.5, 3), Vec3(16, 1.5, 3)});
  EXPECT_EQ(blocked.status, PlanStatus::kNoPath);
}

TEST_F(Replanning, RetimingKeepsThePathAndIsSmoothAtTheSplice) {
  const double ts = 0.4 * curve.duration();
  const ReplanResult res = retimed(input(ts), 2.0, validity, plan_options, options);
  ASSERT_EQ(res.status, ReplanStatus::kOk);
  const Replan* r = &res.replan;
  expectSplicedFrom(*r);
  EXPECT_LT(geometryDeviation(*r), 0.02);
  EXPECT_GT(r->curve.tEnd() - ts, 1.5 * (curve.tEnd() - ts));
}

/// A splice a hair after a knot is moved onto the knot: spliced there, the new curve had a
/// knot span of 2e-13 s, which every peer drops as malformed, so they went on seeing the
/// trajectory it replaced (antipodal24 in process: a vehicle that made way stayed, to its peers,
/// parked on another's start for ever).
TEST_F(Replanning, ASpliceAHairAfterAKnotGivesACurveEveryPeerAccepts) {
  const std::vector<double>& U = curve.knots();
  const double knot = U[static_cast<std::size_t>(curve.degree()) + 2];
  ASSERT_GT(knot, curve.tBegin());
  EXPECT_DOUBLE_EQ(spliceTimeOn(curve, knot + 2.27e-13), knot);
  EXPECT_DOUBLE_EQ(spliceTimeOn(curve, knot - 2.27e-13), knot);
  EXPECT_DOUBLE_EQ(spliceTimeOn(curve, curve.tBegin() + 2.27e-13), curve.tBegin());
  EXPECT_DOUBLE_EQ(spliceTimeOn(curve, knot + 0.01), knot + 0.01) << "only a hair is moved";
  const auto accepted = [&](const spline::BSpline& c) {
    msg::Trajectory t;
    t.vehicle = VehicleId(1);
    t.launch_wall_s = t.start_wall_s = 1000.0;
    t.roadmap_digest = world.digest();
    t.degree = static_cast<std::uint8_t>(c.degree());
    t.control_points = c.controlPoints();
    t.knots = c.knots();
    t.time_scale = 1.0;
    t.status = msg::TrajectoryStatus::kCommitted;
    return msg::validateTrajectory(t, 1000.0);
  };
  // Aside from the start, at rest, as makeWay splices for a vehicle that has just launched.
  const auto aside = [&](double t_s) {
    const Vec3 here = curve.eval(t_s);
    return spliceThrough(input(t_s), {here, here + Vec3(0, 1.5, 0)}, {0.0}, validity, plan_options);
  };
  const ReplanResult hair = aside(curve.tBegin() + 2.27e-13);
  ASSERT_EQ(hair.status, ReplanStatus::kOk);
  EXPECT_EQ(accepted(hair.replan.curve), "knot span below the minimum")
      << "the failure this guards against";
  const ReplanResult snapped = aside(spliceTimeOn(curve, curve.tBegin() + 2.27e-13));
  ASSERT_EQ(snapped.status, ReplanStatus::kOk);
  EXPECT_EQ(accepted(snapped.replan.curve), "");
  const spline::BSpline& c = snapped.replan.curve;
  EXPECT_LT((c.eval(c.tEnd()) - (curve.eval(curve.tBegin()) + Vec3(0, 1.5, 0))).norm(), 1e-6);
}

TEST_F(Replanning, RetimingDeviatesFromTheOldPathByLessThanTheStatedBound) {
  // The bound docs/architecture.md states for time scaling in flight, on a path that bends
  // round the box (the fixture's own path is straight, where re-interpolation is exact): every
  // slow factor of ReplanOptions, splices at a fifth to four fifths of the flight.
  const VehiclePlan bent = planVehicle(world, Vec3(2, 1.5, 3), Vec3(28, 1.5, 3), plan_options);
  ASSERT_EQ(bent.status, PlanStatus::kOk);
  ASSERT_GE(bent.waypoints.size(), 3u);
  curve = *bent.spline;
  route = bent.waypoints;
  route_times = waypointTimes(curve);
  double worst = 0.0;
  for (double f : options.slow_factors) {
    for (double frac : {0.2, 0.4, 0.6, 0.8}) {
      const ReplanResult res =
          retimed(input(frac * curve.duration()), f, validity, plan_options, options);
      ASSERT_EQ(res.status, ReplanStatus::kOk) << f << " " << frac;
      worst = std::max(worst, preciseDeviation(res.replan));
    }
  }
  std::printf("retimed: largest deviation from the old path %.2f mm\n", worst * 1e3);
  EXPECT_LT(worst, kRetimeDeviationBoundM);
}

/// Slowing for one crossing obstacle slows only until the path has passed the crossing: beyond
/// it the vehicle flies its old speed again, and arrives earlier than if slowed to the end.
TEST_F(Replanning, CrossingObstacleIsPassedBySlowingDownUntilPastIt) {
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
  EXPECT_NE(r->note.find("until past the conflict"), std::string::npos) << r->note;
  EXPECT_TRUE(trajectoryClear(r->curve, kStart, ts, threats, validity, &why)) << why;
  expectSplicedFrom(*r);
  EXPECT_LT(geometryDeviation(*r), 0.02);
  const ReplanResult to_the_end = retimed(input(ts), r->factor, validity, plan_options, options);
  ASSERT_TRUE(to_the_end.ok());
  EXPECT_LT(r->curve.tEnd(), to_the_end.replan.curve.tEnd() - 1.0);
  // From x = 20 to 24 (past the crossing, before the end's braking) at the old speed.
  const auto crossing_time = [](const spline::BSpline& c, double x0, double x1) {
    double t0 = -1.0;
    for (double t = c.tBegin(); t < c.tEnd(); t += 0.005) {
      if (t0 < 0.0 && c.eval(t).x() >= x0) t0 = t;
      if (c.eval(t).x() >= x1) return t - t0;
    }
    return -1.0;
  };
  EXPECT_NEAR(crossing_time(r->curve, 20.0, 24.0), crossing_time(curve, 20.0, 24.0),
              0.05 * crossing_time(curve, 20.0, 24.0));
}

/// Of the slow-downs that clear, the one that arrives first is flown: slowing a little to the end
/// can arrive long after slowing more only until past the conflict (antipodal24: slowed by 4 to
/// the end, arriving at 233 s instead of about 80 s). Two crossings at x = 12 and x = 22, the
/// second at several timings; each slow-down that clears is computed alone to compare.
TEST_F(Replanning, TheSlowDownFlownIsTheEarliestArrivalThatClears) {
  const double ts = 0.1 * curve.duration();
  const auto timeAt = [&](double x) {
    for (double t = 0; t < curve.tEnd(); t += 0.01) {
      if (curve.eval(t).x() >= x) return t;
    }
    return curve.tEnd();
  };
  int later_to_the_end = 0;
  for (double lag = -4.0; lag <= 12.0; lag += 1.0) {
    Threats threats;
    threats.moving.push_back(
        movingSphere(Vec3(12, 0.5, 3), Vec3(0, 0.5, 0), kStart + timeAt(12.0) - 11.0, 0.3));
    threats.moving.push_back(
        movingSphere(Vec3(22, 0.5, 3), Vec3(0, 0.5, 0), kStart + timeAt(22.0) + lag - 11.0, 0.3));
    const ReplanResult res = avoidMoving(input(ts), threats, validity, plan_options, options);
    if (!res.ok() || res.replan.kind != ReplanKind::kTimeScaled) continue;
    std::string why;
    EXPECT_TRUE(trajectoryClear(res.replan.curve, kStart, ts, threats, validity, &why)) << why;
    const double t_conflict = firstConflictTime(curve, kStart, ts, threats, validity);
    const double resume_s =
        t_conflict + 2.0 * threats.moving[0].required_m / scenario.limits.v_max_mps;
    double earliest = std::numeric_limits<double>::infinity();
    for (const double f : options.slow_factors) {
      for (const double resume : {resume_s, std::numeric_limits<double>::infinity()}) {
        const ReplanResult c = retimed(input(ts), f, validity, plan_options, options, resume);
        if (!c.ok() || !trajectoryClear(c.replan.curve, kStart, ts, threats, validity)) continue;
        earliest = std::min(earliest, c.replan.curve.tEnd());
        if (!std::isfinite(resume) && f < res.replan.factor &&
            c.replan.curve.tEnd() > res.replan.curve.tEnd() + 1.0) {
          ++later_to_the_end;  // a smaller factor cleared too, to the end, arriving later
        }
      }
    }
    EXPECT_LE(res.replan.curve.tEnd(), earliest + 0.5) << "lag " << lag << ": " << res.replan.note;
  }
  EXPECT_GT(later_to_the_end, 0) << "no timing showed the case";
}

/// Behind a slow vehicle on the same path only a crawl to the end keeps the distance: it is flown
/// only when neither a detour nor a stop on the path clears (a vehicle waiting at a hover
/// resumes later; antipodal24: slowed by 6 to the end, one arrived 250 s late). A resume is never
/// a crawl: it stays parked instead.
TEST_F(Replanning, ACrawlComesAfterAStopOnThePath) {
  const double ts = 0.1 * curve.duration();
  Threats threats;
  threats.moving.push_back(
      movingSphere(curve.eval(ts) + Vec3(4, 0, 0), Vec3(0.25, 0, 0), kStart + ts, 0.3));
  const double t_end = curve.tEnd();
  const double crawl_s = t_end + options.max_slow_down_delay_fraction * (t_end - ts);
  bool crawl_clears = false;
  for (const double f : options.slow_factors) {
    const ReplanResult c = retimed(input(ts), f, validity, plan_options, options);
    if (c.ok() && trajectoryClear(c.replan.curve, kStart, ts, threats, validity)) {
      EXPECT_GT(c.replan.curve.tEnd(), crawl_s) << "factor " << f << " clears and is no crawl";
      crawl_clears = true;
    }
  }
  ASSERT_TRUE(crawl_clears) << "the case needs a crawl that clears";
  const ReplanResult res = avoidMoving(input(ts), threats, validity, plan_options, options);
  ASSERT_TRUE(res.ok());
  EXPECT_NE(res.replan.kind, ReplanKind::kTimeScaled) << res.replan.note;
  std::string why;
  EXPECT_TRUE(trajectoryClear(res.replan.curve, kStart, ts, threats, validity, &why)) << why;
  ReplanOptions crawl_first = options;
  crawl_first.max_slow_down_delay_fraction = 1e9;
  const ReplanResult crawl = avoidMoving(input(ts), threats, validity, plan_options, crawl_first);
  ASSERT_TRUE(crawl.ok());
  EXPECT_EQ(crawl.replan.kind, ReplanKind::kTimeScaled)
      << "without the bound: " << crawl.replan.note;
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

/// The vehicle must wait where another still has to pass (a path along y = 6 through its
/// position, with a goal there): it flies aside to a hover outside every needed region, clear
/// of a vehicle that comes along that path and parks at the splice point for ever.
TEST_F(Replanning, MakeWayHoversOffThePathsOthersStillFly) {
  const double ts = 0.5 * curve.duration();
  const Vec3 here = curve.eval(ts);
  std::vector<roadmap::KeepOut> needed;
  for (double x = 0.5; x < 29.5; x += 0.4) needed.push_back({Vec3(x, 6, 3), 1.25});
  // The other vehicle flies along y = 6 from x = 28 and stands at `here` from then on.
  const double arrive_s = kStart + ts + 10.0;
  spline::BSpline comes(1, {Vec3(28, 6, 3), here, here}, {0, 0, arrive_s - kStart - ts, 1e6, 1e6});
  Threats threats;
  threats.moving.push_back(conflict::makeObstruction(VehicleId(7), comes, kStart + ts, 1.2));
  const ReplanResult res = makeWay(input(ts), threats, needed, validity, plan_options);
  ASSERT_EQ(res.status, ReplanStatus::kOk);
  const Replan& r = res.replan;
  EXPECT_EQ(r.kind, ReplanKind::kMakeWay);
  const Vec3 rest = r.curve.eval(r.curve.tEnd());
  EXPECT_FALSE(insideAny(rest, needed)) << rest.transpose();
  EXPECT_LT(r.curve.derivative(r.curve.tEnd(), 1).norm(), 1e-9) << "it hovers there";
  EXPECT_LE((rest - here).norm(), 6.0 + 1e-9);
  EXPECT_TRUE(std::isinf(firstConflictTime(r.curve, kStart, ts, threats, validity)));
  expectSplicedFrom(r, rest);
  // Stopping on the path instead would stand in the other's way.
  const ReplanResult stop = stopOnPath(input(ts), validity, plan_options, options);
  ASSERT_TRUE(stop.ok());
  EXPECT_TRUE(insideAny(stop.replan.curve.eval(stop.replan.curve.tEnd()), needed));
}

/// With every place within reach needed, there is no way to make.
TEST_F(Replanning, MakeWayFindsNothingWhereEverythingIsNeeded) {
  const double ts = 0.5 * curve.duration();
  const std::vector<roadmap::KeepOut> needed{{curve.eval(ts), 7.0}};
  const ReplanResult res = makeWay(input(ts), Threats{}, needed, validity, plan_options);
  EXPECT_EQ(res.status, ReplanStatus::kNoClearDetour);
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

TEST_F(Replanning, AVehicleStillHoveringAtItsStartAfterALaunchDelayCanBeReplanned) {
  const spline::BSpline delayed =
      curve.shiftedInTime(10.0);  // launched, hovering at the start for 10 s
  // The flight supervisor splices such a vehicle where its motion begins.
  ReplanInput in = input(delayed.tBegin());
  in.current = &delayed;
  const ReplanResult slow = retimed(in, 1.5, validity, plan_options, options);
  ASSERT_TRUE(slow.ok()) << toString(slow.status);
  EXPECT_LT((slow.replan.curve.eval(delayed.tBegin()) - delayed.eval(0.0)).norm(), 1e-9);
  EXPECT_LT((slow.replan.curve.eval(slow.replan.curve.tEnd()) - in.goal_m).norm(), 1e-6);
  EXPECT_GT(slow.replan.curve.tEnd(), delayed.tEnd());
  Threats threats;
  threats.moving.push_back(movingSphere(delayed.eval(delayed.tBegin() + 0.5 * curve.duration()),
                                        Vec3::Zero(), kStart, 1.0));
  EXPECT_NO_THROW(avoidMoving(in, threats, validity, plan_options, options));
  in.splice_time_s = 4.0;  // and a splice before it is no misuse
  EXPECT_NO_THROW(avoidMoving(in, threats, validity, plan_options, options));
  EXPECT_TRUE(retimed(in, 1.5, validity, plan_options, options).ok());
}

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

/// Just after lift-off the body is nearly at rest: it stops within its (millimetre) braking
/// distance at once. It used to creep to the next path sample for up to 25 minutes, or to fail
/// the fit, and a vehicle that stopped so sat far short of its goal past its timeout.
TEST_F(Replanning, StopJustAfterLiftOffIsImmediate) {
  for (double dt : {1e-3, 0.01, 0.05, 0.2, 0.5}) {
    const double ts = curve.tBegin() + dt;
    const ReplanResult res = stopOnPath(input(ts), validity, plan_options, options);
    ASSERT_EQ(res.status, ReplanStatus::kOk) << dt;
    const Replan& r = res.replan;
    const double speed = curve.derivative(ts, 1).norm();
    const double te = r.curve.tEnd();
    EXPECT_LT(te - ts, 2.5) << "lift-off + " << dt << " s at " << speed << " m/s";
    EXPECT_LT(r.curve.derivative(te, 1).norm(), 1e-9);
    // Within the braking distance stopOnPath allows (2 v² / 2a plus the reaction to |a|).
    const double a = scenario.limits.a_max_mps2;
    const double brake_m = speed * speed / a + curve.derivative(ts, 2).norm() * speed / a;
    EXPECT_LE((r.curve.eval(te) - curve.eval(ts)).norm(), brake_m + 1e-6) << dt;
    EXPECT_LT(geometryDeviation(r), 0.02);
    expectSplicedFrom(r, r.curve.eval(te));
  }
}

}  // namespace
}  // namespace swarm::plan
