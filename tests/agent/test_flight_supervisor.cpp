/// FlightSupervisor: the flown curve on the simulated clock, arrival at the goal only, and a
/// replan when a threat it must give way to meets the trajectory.

#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "swarm/agent/flight_supervisor.h"
#include "swarm/agent/peer_table.h"
#include "swarm/spline/thesis_spline.h"
#include "swarm/spline/trajectory_fit.h"

namespace swarm::agent {
namespace {

const char* kScenario = R"(
name: supervisor
bounds: {min: [0, 0, 0], max: [20, 10, 5]}
obstacles: []
vehicle_limits: {size_m: 0.3, v_max_mps: 1.0, a_max_mps2: 1.0, reaction_time_s: 0.1}
roadmap: {seed: 1, samples: 300, k_neighbours: 10, max_edge_length_m: 4.0}
separation_m: 1.0
vehicles:
  - {id: 1, start: [2, 5, 2], goal: [18, 5, 2]}
)";

constexpr double kLaunch = 1000.0;

struct Fixture : ::testing::Test {
  config::Scenario scenario = config::parseScenario(kScenario, "supervisor");
  plan::World world{scenario};
  std::vector<std::string> lines;
  SimClock clock{2.0};
  FlightSupervisor flight{
      {}, Vec3(18, 5, 2), clock, [this](const std::string&, const std::string& l) {
        lines.push_back(l);
      }};
  spline::BSpline straight(const Vec3& a, const Vec3& b) const {
    spline::FitOptions f;
    f.v_max_mps = 1.0;
    f.a_max_mps2 = 1.0;
    return *spline::fitTimedSpline({a, b}, f);
  }
  /// A vehicle flying head-on from the goal, seen at `now_wall_s`, as threat and validation.
  FlightThreats oncomingAt(double now_wall_s) const {
    const conflict::Obstruction oncoming = conflict::makeObstruction(
        VehicleId(2), straight(Vec3(18, 5, 2), Vec3(2, 5, 2)), clock.toSim_s(now_wall_s), 1.0);
    FlightThreats threats;
    threats.trigger.moving = {oncoming};
    threats.validate.moving = {oncoming};
    return threats;
  }
  /// A wall clock that reads `readings` in turn and stays at the last: a check that took from
  /// the first to the last.
  static WallClock readOnce(std::vector<double>& readings) {
    return [&readings] {
      const double t = readings.front();
      if (readings.size() > 1) readings.erase(readings.begin());
      return t;
    };
  }
  /// A supervisor with `options` reading `wall_now`, launched at kLaunch on the straight path
  /// from the start to `to` (the goal, or short of it).
  FlightSupervisor launchedStraight(WallClock wall_now, FlightOptions options = {},
                                    const Vec3& to = Vec3(18, 5, 2)) {
    FlightSupervisor f{std::move(options), Vec3(18, 5, 2), clock,
                       [this](const std::string&, const std::string& l) { lines.push_back(l); },
                       std::move(wall_now)};
    const spline::BSpline c = straight(Vec3(2, 5, 2), to);
    f.launch(c, {Vec3(2, 5, 2), to}, {c.tBegin(), c.tEnd()}, kLaunch, kLaunch);
    return f;
  }
  void launch() {
    const spline::BSpline c = straight(Vec3(2, 5, 2), Vec3(18, 5, 2));
    flight.launch(c, {Vec3(2, 5, 2), Vec3(18, 5, 2)}, {c.tBegin(), c.tEnd()}, kLaunch, kLaunch);
  }
};

TEST_F(Fixture, FliesTheCurveOnTheSimulatedClockAndArrivesAtTheGoal) {
  launch();
  const spline::BSpline& c = flight.curve();
  EXPECT_DOUBLE_EQ(flight.flightTime_sim_s(kLaunch + 1.0), 2.0);
  EXPECT_TRUE(flight.position(kLaunch + 1.0).isApprox(c.eval(2.0)));
  // A state reports metres per wall second: twice the simulated speed at time scale 2.
  EXPECT_TRUE(flight.velocity_mps_wall(kLaunch + 1.0).isApprox(c.derivative(2.0, 1) * 2.0));
  const double end_wall = kLaunch + c.tEnd() / 2.0 + 1e-9;
  EXPECT_FALSE(flight.arrivedAt(end_wall - 0.01));
  EXPECT_TRUE(flight.arrivedAt(end_wall));
  EXPECT_TRUE(flight.position(end_wall + 5.0).isApprox(Vec3(18, 5, 2)));
}

TEST_F(Fixture, NothingInTheWayKeepsTheTrajectory) {
  launch();
  EXPECT_TRUE(flight.checkDue(kLaunch + 0.2));
  const plan::PlanOptions opts = plan::planOptionsFor(scenario);
  EXPECT_FALSE(flight.check(kLaunch + 0.2, {}, world, opts));
  EXPECT_FALSE(flight.checkDue(kLaunch + 0.3));
  flight.markDirty();
  EXPECT_TRUE(flight.checkDue(kLaunch + 0.3));
  EXPECT_EQ(flight.replans(), 0);
}

TEST_F(Fixture, OncomingThreatIsAvoidedByAReplan) {
  launch();
  const double now = kLaunch + 0.5;
  const FlightThreats threats = oncomingAt(now);
  const plan::PlanOptions opts = plan::planOptionsFor(scenario);
  ASSERT_TRUE(flight.check(now, threats, world, opts));
  const plan::WorldValidity validity(world, opts);
  EXPECT_EQ(flight.replans(), 1);
  // The new curve keeps the flown head and no longer meets the threat.
  EXPECT_TRUE(flight.position(now).isApprox(straight(Vec3(2, 5, 2), Vec3(18, 5, 2)).eval(1.0)));
  EXPECT_TRUE(plan::trajectoryClear(flight.curve(), clock.toSim_s(kLaunch),
                                    flight.flightTime_sim_s(now), threats.validate, validity));
}

/// A check that takes longer than its lead (a loaded machine) computes a replan whose splice the
/// body has already passed: it is discarded, not committed (the body would jump back), and the
/// next check splices 1.5 times that cost ahead, so its replan keeps the flown curve until then.
TEST_F(Fixture, AReplanComputedAfterTheBodyPassedItsSpliceIsDiscarded) {
  std::vector<double> readings;
  FlightSupervisor slow = launchedStraight(readOnce(readings));
  const spline::BSpline flown = slow.curve();
  const double now = kLaunch + 0.5;
  const FlightThreats threats = oncomingAt(now);
  const plan::PlanOptions opts = plan::planOptionsFor(scenario);

  // Begun at 0.5 s, done at 1.5 s: the splice 0.4 s wall (0.8 s simulated) ahead of the body at
  // 1 s simulated is behind it at 3 s.
  readings = {now, now + 1.0};
  EXPECT_FALSE(slow.check(now, threats, world, opts));
  EXPECT_EQ(slow.replans(), 0);
  EXPECT_TRUE(slow.curve().eval(10.0).isApprox(flown.eval(10.0)));
  ASSERT_FALSE(lines.empty());
  EXPECT_NE(lines.back().find("replan discarded"), std::string::npos) << lines.back();
  EXPECT_TRUE(slow.checkDue(now + 1.0)) << "checked again at once";

  // The next check, quick, splices 1.5 s wall (3 s simulated) ahead of the body at 3 s.
  const double later = now + 1.0;
  readings = {later, later};
  ASSERT_TRUE(slow.check(later, threats, world, opts));
  EXPECT_EQ(slow.replans(), 1);
  for (const double t : {3.0, 4.5, 5.9}) {
    EXPECT_TRUE(slow.curve().eval(t).isApprox(flown.eval(t), 1e-9)) << t;
  }
  const plan::WorldValidity validity(world, opts);
  EXPECT_TRUE(
      plan::trajectoryClear(slow.curve(), clock.toSim_s(kLaunch), 3.0, threats.validate, validity));
}

/// A check on a loaded machine searches slow-downs and detours only for half the time left
/// before the body reaches the splice: past that it answers with a stop on the path, which the
/// body can still fly, rather than a better replan it would be discarded for finishing late.
TEST_F(Fixture, ACheckPastItsSearchDeadlineBrakesOnThePath) {
  std::vector<double> readings;
  FlightSupervisor loaded = launchedStraight(readOnce(readings));
  const spline::BSpline flown = loaded.curve();
  const double now = kLaunch + 0.5;
  const FlightThreats threats = oncomingAt(now);
  const plan::PlanOptions opts = plan::planOptionsFor(scenario);

  // The splice lies 0.4 s wall ahead; the search's deadline 0.2 s. Every reading after the first
  // is 0.3 s on: past the deadline, before the splice.
  readings = {now, now + 0.3};
  ASSERT_TRUE(loaded.check(now, threats, world, opts));
  ASSERT_EQ(loaded.replans(), 1);
  const auto replanned = std::find_if(lines.begin(), lines.end(), [](const std::string& l) {
    return l.find("replanned in flight") != std::string::npos;
  });
  ASSERT_NE(replanned, lines.end());
  EXPECT_NE(replanned->find("stop on path"), std::string::npos) << *replanned;
  EXPECT_NE(std::find_if(lines.begin(), lines.end(),
                         [](const std::string& l) {
                           return l.find("search cut short") != std::string::npos;
                         }),
            lines.end());
  // It brakes to a hover on the path, short of the oncoming vehicle's reach.
  const Vec3 rest = loaded.curve().eval(loaded.curve().tEnd());
  EXPECT_NEAR(rest.y(), 5.0, 1e-6);
  EXPECT_LT(rest.x(), 18.0);
  EXPECT_TRUE(loaded.curve().eval(1.0).isApprox(flown.eval(1.0), 1e-9));

  // Unhurried, the same check finds the detour.
  FlightSupervisor idle = launchedStraight([now] { return now; });
  lines.clear();
  ASSERT_TRUE(idle.check(now, threats, world, opts));
  ASSERT_FALSE(lines.empty());
  EXPECT_EQ(lines.back().find("stop on path"), std::string::npos) << lines.back();
}

/// Giving way in flight is pairwise, and vehicles can give way in a ring: each slows for the
/// next, which slows for the next, and at every check the one it gives way to meets it again
/// (antipodal24_pillar once: four vehicles slowed by 1.25 at every check until their arrivals
/// lay a day ahead). Here a crossing vehicle, too wide to pass beside, is re-timed at every
/// check to reach the crossing when this one does. Slow-downs stop once they would arrive
/// later than max_delay_sim_s after the launch's arrival: then the vehicle brakes on its path,
/// short of the crossing.
TEST_F(Fixture, GivingWayInARingSlowsByAtMostTheMaxDelayThenBrakes) {
  const plan::PlanOptions opts = plan::planOptionsFor(scenario);
  const plan::WorldValidity validity(world, opts);
  const auto crossingAt = [&](const FlightSupervisor& f, double now_wall_s) {
    // When this vehicle's curve reaches x = 10 (x grows along it), on the simulated clock.
    double lo = f.flightTime_sim_s(now_wall_s), hi = f.curve().tEnd();
    for (int i = 0; i < 60; ++i) {
      const double mid = 0.5 * (lo + hi);
      (f.curve().eval(mid).x() < 10.0 ? lo : hi) = mid;
    }
    const spline::BSpline across = straight(Vec3(10, 0, 2), Vec3(10, 10, 2));
    const double at_sim_s = clock.toSim_s(kLaunch) + lo;
    FlightThreats threats;
    threats.trigger.moving = {
        conflict::makeObstruction(VehicleId(2), across, at_sim_s - across.tEnd() / 2.0, 3.0)};
    threats.validate = threats.trigger;
    return threats;
  };
  const auto flyRing = [&](double max_delay_sim_s, double* latest_end_s) {
    FlightOptions o;
    o.max_delay_sim_s = max_delay_sim_s;
    FlightSupervisor f = launchedStraight({}, o);
    *latest_end_s = 0.0;
    for (int k = 0; k < 16; ++k) {
      const double now = kLaunch + 0.5 + 0.2 * k;
      const FlightThreats threats = crossingAt(f, now);
      f.check(now, threats, world, opts);
      *latest_end_s = std::max(*latest_end_s, f.curve().tEnd());
      if (f.curve().eval(f.curve().tEnd()).x() < 10.0) {
        // Braked short of the crossing: clear of the crossing vehicle for ever.
        EXPECT_TRUE(plan::trajectoryClear(f.curve(), clock.toSim_s(kLaunch),
                                          f.flightTime_sim_s(now), threats.validate, validity));
        return true;
      }
    }
    return false;
  };
  const double arrival_s = straight(Vec3(2, 5, 2), Vec3(18, 5, 2)).tEnd();
  double latest_end_s = 0.0;
  ASSERT_FALSE(flyRing(1e6, &latest_end_s)) << "without the bound the ring slows on";
  EXPECT_GT(latest_end_s, arrival_s + 1000.0) << "the ring delays by more than a thousand seconds";
  lines.clear();
  ASSERT_TRUE(flyRing(30.0, &latest_end_s)) << "with it the vehicle brakes on its path";
  EXPECT_LE(latest_end_s, arrival_s + 30.0 + 1e-9);
  EXPECT_NE(std::find_if(lines.begin(), lines.end(),
                         [](const std::string& l) {
                           return l.find("past the latest arrival") != std::string::npos;
                         }),
            lines.end());
}

/// Parked short of its goal behind a wall of regions (vehicles standing 1.76 m apart across the
/// world at x = 14): at their full radius (1.25 m) they close the way, at the tight fraction
/// (1.05 m) a route passes between them, as the launch's second re-route would. Without the
/// fraction the resume finds no route.
TEST_F(Fixture, AResumeWalledInByRegionsTriesThemTighter) {
  config::Scenario dense = scenario;
  dense.roadmap.samples = 3000;
  const plan::World dense_world{dense};
  const plan::PlanOptions opts = plan::planOptionsFor(dense);
  FlightThreats threats;
  for (double y = 0.0; y < 11.0; y += 1.76) {
    for (double z = 0.0; z < 6.0; z += 1.76) threats.standing.push_back({Vec3(14, y, z), 1.25});
  }
  const auto parkedAt10 = [&](double fraction) {
    FlightOptions o;
    o.tight_keep_out_fraction = fraction;
    FlightSupervisor f = launchedStraight({}, o, Vec3(10, 5, 2));
    const double now = kLaunch + f.curve().tEnd() / clock.scale() + 1.0;
    EXPECT_TRUE(f.parkedShortOfGoal(now));
    const bool resumed = f.check(now, threats, dense_world, opts);
    return std::make_pair(resumed, f.curve());
  };
  lines.clear();
  EXPECT_FALSE(parkedAt10(1.0).first);
  ASSERT_FALSE(lines.empty());
  EXPECT_NE(lines.back().find("route_unrepairable"), std::string::npos) << lines.back();
  const auto [resumed, curve] = parkedAt10(1.05 / 1.25);
  ASSERT_TRUE(resumed);
  EXPECT_LT((curve.eval(curve.tEnd()) - Vec3(18, 5, 2)).norm(), 0.05);
}

/// The same wall as the negotiation's keep-outs round a blocker's path (the plan's, not where
/// anyone stands): flown and left long ago, it walled off the only way home (fr079_corridor6 at
/// 300 ms: vehicle 3 stayed parked by its start after everyone else had arrived). The resume
/// tries without those keep-outs last; where anyone stands is still kept out of.
TEST_F(Fixture, AResumeWalledInByABlockersPathGoesHomeWithoutIt) {
  config::Scenario dense = scenario;
  dense.roadmap.samples = 3000;
  const plan::World dense_world{dense};
  plan::PlanOptions walled = plan::planOptionsFor(dense);
  for (double y = 0.0; y < 11.0; y += 1.0) {
    for (double z = 0.0; z < 6.0; z += 1.0) walled.query.keep_out.push_back({Vec3(14, y, z), 1.25});
  }
  FlightThreats threats;
  threats.standing.push_back({Vec3(16, 5, 2), 1.25});
  FlightOptions o;
  o.tight_keep_out_fraction = 1.05 / 1.25;
  FlightSupervisor f = launchedStraight({}, o, Vec3(10, 5, 2));
  const double now = kLaunch + f.curve().tEnd() / clock.scale() + 1.0;
  ASSERT_TRUE(f.parkedShortOfGoal(now));
  ASSERT_TRUE(f.check(now, threats, dense_world, walled));
  const spline::BSpline& c = f.curve();
  EXPECT_LT((c.eval(c.tEnd()) - Vec3(18, 5, 2)).norm(), 0.05);
  // The way home keeps clear of the vehicle standing at (16, 5, 2), on the straight line.
  double nearest = 1e9;
  for (int k = 0; k <= 2000; ++k) {
    const double t = c.tBegin() + c.duration() * k / 2000;
    nearest = std::min(nearest, (c.eval(t) - Vec3(16, 5, 2)).norm());
  }
  EXPECT_GE(nearest, 1.0);
}

/// A lost vehicle's region walls off the world at x = 12 (it may be anywhere there) while a
/// vehicle heard flies head-on along the path. Nothing clears both; braking on the path waits
/// where the oncoming vehicle arrives. The replan keeps clear of the vehicle surely there.
TEST_F(Fixture, WhereALostRegionBlocksEveryWayTheVehiclesHeardAreStillAvoided) {
  launch();
  const double now = kLaunch + 0.5;
  FlightThreats threats = oncomingAt(now);
  const plan::Threats heard = threats.validate;
  // Lost vehicle 3's published trajectory: it last stood in the wall.
  threats.lost_plans.moving.push_back(conflict::makeObstruction(
      VehicleId(3), spline::BSpline::constant(Vec3(12, 5, 2)), clock.toSim_s(now), 1.0));
  for (double y = 0.0; y <= 10.0; y += 0.5) {
    for (double z = 0.0; z <= 5.0; z += 0.5) {
      const conflict::Obstruction wall = conflict::makeObstruction(
          VehicleId(3), spline::BSpline::constant(Vec3(12, y, z)), clock.toSim_s(now), 1.0);
      threats.trigger.moving.push_back(wall);
      threats.validate.moving.push_back(wall);
    }
  }
  const plan::PlanOptions opts = plan::planOptionsFor(scenario);
  const plan::WorldValidity validity(world, opts);
  const double from = flight.flightTime_sim_s(now);
  ASSERT_TRUE(flight.check(now, threats, world, opts));
  EXPECT_FALSE(plan::trajectoryClear(flight.curve(), clock.toSim_s(kLaunch), from, threats.validate,
                                     validity));
  std::string why;
  EXPECT_TRUE(
      plan::trajectoryClear(flight.curve(), clock.toSim_s(kLaunch), from, heard, validity, &why))
      << why;
  ASSERT_FALSE(lines.empty());
  EXPECT_NE(lines.back().find("not of where lost ones may be"), std::string::npos) << lines.back();
}

/// In flight, two vehicles order themselves by passesFirstInFlight on each one's samples of both
/// paths; a vehicle flying a thesis-shifted curve must sample its own path as its peers sample
/// it (before the shift), or each side reads different meeting fractions and times.
TEST_F(Fixture, ItsPathSamplesAreThoseItsPeersHoldOfTheSameTrajectory) {
  const std::vector<Vec3> w = {Vec3(2, 5, 2),  Vec3(5, 8, 2),  Vec3(8, 5, 2),
                               Vec3(11, 8, 2), Vec3(14, 5, 2), Vec3(18, 5, 2)};
  const spline::BSpline shifted =
      spline::thesisSpline(w, 0.0, 10.0).withKnotsShiftedAfterStart(1.5);
  flight.launch(shifted, w, {}, kLaunch, kLaunch);

  msg::Trajectory t;
  t.vehicle = VehicleId(1);
  t.revision = 1;
  t.launch_wall_s = kLaunch;
  t.start_wall_s = kLaunch;
  t.roadmap_digest = "d";
  t.status = msg::TrajectoryStatus::kCommitted;
  t.degree = shifted.degree();
  t.control_points = shifted.controlPoints();
  t.knots = shifted.knots();
  PeerTable peer_view{VehicleId(2), "d"};
  std::string why;
  ASSERT_TRUE(peer_view.offer(t, kLaunch, why)) << why;
  const conflict::PathSamples& theirs = peer_view.peers().at(VehicleId(1)).path;
  ASSERT_EQ(flight.path().points.size(), theirs.points.size());
  for (std::size_t i = 0; i < theirs.points.size(); ++i) {
    EXPECT_TRUE(flight.path().points[i].isApprox(theirs.points[i], 1e-12)) << i;
  }
  // The shift moves the sampled geometry, so sampling the flown curve would differ.
  const conflict::PathSamples flown = conflict::samplePath(shifted);
  double moved = 0.0;
  for (std::size_t i = 0; i < std::min(flown.points.size(), theirs.points.size()); ++i) {
    moved = std::max(moved, (flown.points[i] - theirs.points[i]).norm());
  }
  EXPECT_GT(moved, 1e-3);
}

TEST(FlightOptions, BadValuesAreNamed) {
  FlightOptions o;
  o.check_period_wall_s = 0.0;
  try {
    o.validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("check_period_wall_s"), std::string::npos);
  }
  FlightOptions d;
  d.max_delay_sim_s = -1.0;
  try {
    d.validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("max_delay_sim_s"), std::string::npos);
  }
}

}  // namespace
}  // namespace swarm::agent
