/// PeerObstructions: a lost peer's region binds each point of its path from when its plan reaches
/// it, so a vehicle flying ahead of it on the same path is not caught, one crossing behind it is.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include <string>
#include <vector>

#include "swarm/agent/negotiator.h"
#include "swarm/agent/peer_obstructions.h"
#include "swarm/plan/replan.h"

namespace swarm::agent {
namespace {

constexpr double kT0 = 1000.0;

/// Vehicle 2 flies from (0,0,2) to (20,0,2) at 1 m/s from kT0 (a Bézier with equally spaced
/// control points: uniform speed).
msg::Trajectory lineOf(double start_wall_s) {
  msg::Trajectory t;
  t.vehicle = VehicleId(2);
  t.revision = 1;
  t.launch_wall_s = start_wall_s;
  t.start_wall_s = start_wall_s;
  t.roadmap_digest = "d";
  t.status = msg::TrajectoryStatus::kCommitted;
  t.control_points = {Vec3(0, 0, 2), Vec3(20.0 / 3, 0, 2), Vec3(40.0 / 3, 0, 2), Vec3(20, 0, 2)};
  t.knots = {0, 0, 0, 0, 20, 20, 20, 20};
  return t;
}

/// Vehicle 2's state sent at sent_wall_s, hearing nobody.
msg::VehicleState stateOf(double sent_wall_s, const Vec3& position_m, msg::Phase phase) {
  msg::VehicleState s;
  s.vehicle = VehicleId(2);
  s.sent_wall_s = sent_wall_s;
  s.position_m = position_m;
  s.phase = phase;
  return s;
}

/// Vehicles 1 and 2 side by side in open space, at `time_scale` simulated s per wall s.
config::Scenario twoVehicles(double time_scale) {
  return config::parseScenario(R"(
name: two
bounds: {min: [-5, -10, 0], max: [25, 10, 5]}
obstacles: []
vehicle_limits: {size_m: 0.3, v_max_mps: 1.0, a_max_mps2: 1.0, reaction_time_s: 0.1}
roadmap: {seed: 1, samples: 50, k_neighbours: 6, max_edge_length_m: 4.0}
separation_m: 1.0
runtime: {time_scale: )" + std::to_string(time_scale) +
                                   R"(}
vehicles:
  - {id: 1, start: [0, 5, 2], goal: [20, 5, 2]}
  - {id: 2, start: [0, 0, 2], goal: [20, 0, 2]}
)",
                               "two");
}

/// Vehicle 1's view of vehicle 2 (which flies lineOf) in open space, or `viewer`'s.
struct TwoVehicles : ::testing::Test {
  explicit TwoVehicles(double time_scale = 1.0, VehicleId viewer = VehicleId(1))
      : self(viewer), scenario(twoVehicles(time_scale)) {}
  VehicleId self;
  config::Scenario scenario;
  PeerTable table{self, "d"};
  PeerHealth health{self,
                    {VehicleId(1), VehicleId(2)},
                    PeerHealthOptions{},
                    [](const std::string&, const std::string&) {}};
  PeerObstructions view{PeerObstructionOptions{}, scenario, health, self};
  /// Vehicle 2 negotiating, waiting at its start to launch at kT0 + 30: what it published.
  msg::Trajectory offerWaiting() {
    msg::Trajectory t = lineOf(kT0 + 30.0);
    t.status = msg::TrajectoryStatus::kNegotiating;
    std::string why;
    EXPECT_TRUE(table.offer(t, kT0, why)) << why;
    return t;
  }
};

struct LostPeer : TwoVehicles {
  /// Vehicle 2 last heard at x = 5 (kT0 + 5), lost since.
  void SetUp() override {
    std::string why;
    ASSERT_TRUE(table.offer(lineOf(kT0), kT0, why)) << why;
    ASSERT_TRUE(
        table.offerState(stateOf(kT0 + 5.0, Vec3(5, 0, 2), msg::Phase::kFlying), kT0 + 5.0, why))
        << why;
    ASSERT_TRUE(table.markLost(VehicleId(2)));
  }
  std::vector<conflict::Obstruction> region(double now_wall_s) const {
    return view.lostRegion(table.peers().at(VehicleId(2)), now_wall_s);
  }
};

/// A straight flight from a to b over [t0, t1] (absolute simulated seconds = wall, scale 1).
spline::BSpline flight(const Vec3& a, const Vec3& b, double t0, double t1) {
  return spline::BSpline(3, {a, a + (b - a) / 3.0, a + 2.0 * (b - a) / 3.0, b},
                         {t0, t0, t0, t0, t1, t1, t1, t1});
}

bool conflicts(const spline::BSpline& mine, const std::vector<conflict::Obstruction>& region) {
  return conflict::firstConflict(conflict::makeTimedCurve(mine, 0.0), region).has_value();
}

TEST_F(LostPeer, VehicleAheadOnTheSamePathIsNotCaughtAsTimeGoesOn) {
  // Four seconds ahead of the lost peer's plan, on its path and beyond its end: x = t - kT0 + 4.
  const spline::BSpline ahead = flight(Vec3(10, 0, 2), Vec3(24, 0, 2), kT0 + 6.0, kT0 + 20.0);
  for (double now = kT0 + 6.5; now < kT0 + 20.0; now += 0.5) {
    EXPECT_FALSE(conflicts(ahead.tailFrom(now), region(now))) << "at " << now - kT0;
  }
}

TEST_F(LostPeer, CrossingBehindItsPlanConflictsCrossingAheadDoesNot) {
  // Its plan reaches x = 15 at 15 s: it may be stopped there from then on.
  const spline::BSpline behind = flight(Vec3(15, -5, 2), Vec3(15, 5, 2), kT0 + 15.0, kT0 + 25.0);
  const spline::BSpline before = flight(Vec3(15, -5, 2), Vec3(15, 5, 2), kT0 + 6.0, kT0 + 11.0);
  EXPECT_TRUE(conflicts(behind, region(kT0 + 6.0)));
  EXPECT_FALSE(conflicts(before, region(kT0 + 6.0)));
}

TEST_F(LostPeer, LastPositionIsBlockedAtAllTimes) {
  const spline::BSpline across = flight(Vec3(5, -5, 2), Vec3(5, 5, 2), kT0 + 6.0, kT0 + 16.0);
  EXPECT_TRUE(conflicts(across, region(kT0 + 6.0)));
}

TEST_F(LostPeer, PathBehindWhereItWasHeardIsFree) {
  // It was heard at x = 5: it is not at x = 2, where its plan passed earlier.
  const spline::BSpline across = flight(Vec3(2, -5, 2), Vec3(2, 5, 2), kT0 + 6.0, kT0 + 16.0);
  EXPECT_FALSE(conflicts(across, region(kT0 + 6.0)));
}

/// Where a flying peer still has to pass: its path from where it is now on, and its goal; the
/// part it has flown and a lost peer's path are not needed.
using StillNeeded = TwoVehicles;

TEST_F(StillNeeded, AFlyingPeersPathAheadAndItsGoal) {
  std::string why;
  ASSERT_TRUE(table.offer(lineOf(kT0), kT0, why)) << why;
  // At kT0 + 10 vehicle 2 is at x = 10: [10, 20] is still needed, [0, 9] no longer.
  const std::vector<roadmap::KeepOut> needed = view.stillNeeded(table, kT0 + 10.0, 1.25);
  ASSERT_FALSE(needed.empty());
  EXPECT_TRUE(plan::insideAny(Vec3(15, 0.5, 2), needed));
  EXPECT_TRUE(plan::insideAny(Vec3(20, 1.0, 2), needed)) << "its goal";
  EXPECT_FALSE(plan::insideAny(Vec3(5, 0, 2), needed)) << "already flown";
  EXPECT_FALSE(plan::insideAny(Vec3(15, 2.0, 2), needed)) << "beyond 1.25 x the separation";
  // Arrived, or lost: it stands where it is and needs no way.
  EXPECT_TRUE(view.stillNeeded(table, kT0 + 25.0, 1.25).empty());
  ASSERT_TRUE(table.markLost(VehicleId(2)));
  EXPECT_TRUE(view.stillNeeded(table, kT0 + 10.0, 1.25).empty());
}

/// A peer whose trajectory stopped short of its goal still has to go from where it stands to its
/// goal (the scenario's): a vehicle parked there is in its way.
TEST_F(StillNeeded, APeerParkedShortOfItsGoalNeedsTheWayOnToIt) {
  msg::Trajectory stopped = lineOf(kT0);
  stopped.control_points = {Vec3(0, 0, 2), Vec3(8.0 / 3, 0, 2), Vec3(16.0 / 3, 0, 2),
                            Vec3(8, 0, 2)};
  std::string why;
  ASSERT_TRUE(table.offer(stopped, kT0, why)) << why;
  const std::vector<roadmap::KeepOut> needed = view.stillNeeded(table, kT0 + 25.0, 1.25);
  EXPECT_TRUE(plan::insideAny(Vec3(8, 0, 2), needed)) << "where it stands";
  EXPECT_TRUE(plan::insideAny(Vec3(14, 0.5, 2), needed)) << "on to its goal";
  EXPECT_TRUE(plan::insideAny(Vec3(20, 1.0, 2), needed)) << "its goal";
  EXPECT_FALSE(plan::insideAny(Vec3(5, 0, 2), needed)) << "already flown";
  EXPECT_FALSE(plan::insideAny(Vec3(14, 2.0, 2), needed)) << "beyond 1.25 x the separation";
}

/// A peer still negotiating stands at its start; once its launch time has come (within the
/// time it takes to hear this vehicle), it may be flying what it published: the swarm launches
/// together and its commit may be on the way.
TEST_F(TwoVehicles, ANegotiatingPeerMayBeFlyingOnceItsLaunchTimeHasCome) {
  offerWaiting();
  const auto flying = [](const std::vector<conflict::Obstruction>& os) {
    return std::count_if(os.begin(), os.end(), [](const conflict::Obstruction& o) {
      return (o.curve.eval(o.curve.tEnd()) - Vec3(20, 0, 2)).norm() < 1e-9;
    });
  };
  const std::vector<conflict::Obstruction> waiting = view.inFlight(table, kT0, true, {});
  ASSERT_EQ(waiting.size(), 1u);
  EXPECT_TRUE(waiting.front().curve.eval(0.0).isApprox(Vec3(0, 0, 2))) << "at its start";
  EXPECT_EQ(flying(waiting), 0);
  const std::vector<conflict::Obstruction> launching = view.inFlight(table, kT0 + 29.5, true, {});
  EXPECT_EQ(launching.size(), 2u);
  EXPECT_EQ(flying(launching), 1) << "its published flight from its launch time";
}

/// A vehicle planning its launch sees a waiting peer's start until the peer's launch time (one
/// whose goal it is, in a swap, arrives later); one in flight until the peer leaves (its launch
/// time may still move while it waits for others), so the launch plans around the start for at
/// least as long as its first flight check will.
TEST_F(TwoVehicles, AWaitingPeersStartBindsUntilItsLaunchTimeOrUntilItLeaves) {
  msg::Trajectory t = offerWaiting();
  std::string why;
  const Peer& peer = table.peers().at(VehicleId(2));
  const std::vector<conflict::Obstruction> planning =
      view.waiting(peer, kT0, PeerObstructions::Viewer::kPlanning);
  ASSERT_EQ(planning.size(), 1u);
  EXPECT_TRUE(planning.front().curve.eval(0.0).isApprox(Vec3(0, 0, 2)));
  EXPECT_DOUBLE_EQ(planning.front().binds_until_sim_s, view.clock().toSim_s(kT0 + 30.0));
  const std::vector<conflict::Obstruction> flying =
      view.waiting(peer, kT0, PeerObstructions::Viewer::kFlying);
  ASSERT_EQ(flying.size(), 1u);
  EXPECT_FALSE(std::isfinite(flying.front().binds_until_sim_s));
  EXPECT_FALSE(view.launching(peer, kT0));
  EXPECT_TRUE(view.launching(peer, kT0 + 29.5));
  EXPECT_EQ(view.waiting(peer, kT0 + 29.5, PeerObstructions::Viewer::kPlanning).size(), 2u)
      << "and its published flight";
  t.status = msg::TrajectoryStatus::kCommitted;
  t.revision = 2;
  ASSERT_TRUE(table.offer(t, kT0, why)) << why;
  EXPECT_TRUE(view.waiting(table.peers().at(VehicleId(2)), kT0, PeerObstructions::Viewer::kPlanning)
                  .empty())
      << "it left";
}

/// A launching peer's plan binds a vehicle still planning whole (it gives way while it can), and
/// one committing or in flight only over the reaction time past the peer's launch: once the peer
/// hears that commit it yields, and a commit of its own made without hearing it is seen in time.
/// A peer that cannot hear this vehicle binds everyone whole: it may fly what it published.
TEST_F(TwoVehicles, ALaunchingPeersPlanBindsACommittingVehicleOverTheReactionTimeOnly) {
  offerWaiting();
  std::string why;
  const Peer& peer = table.peers().at(VehicleId(2));
  const double give_way = PeerObstructionOptions{}.give_way_wall_s;
  const auto planUntil = [&](double now_wall_s, PeerObstructions::Viewer viewer) {
    const std::vector<conflict::Obstruction> o = view.waiting(peer, now_wall_s, viewer);
    EXPECT_EQ(o.size(), 2u) << "its start and its plan";
    return o.size() == 2u ? o.back().binds_until_sim_s : 0.0;
  };
  using V = PeerObstructions::Viewer;
  EXPECT_FALSE(std::isfinite(planUntil(kT0 + 29.5, V::kPlanning)));
  EXPECT_DOUBLE_EQ(planUntil(kT0 + 29.5, V::kLaunching),
                   view.clock().toSim_s(kT0 + 30.0 + give_way));
  EXPECT_DOUBLE_EQ(planUntil(kT0 + 29.5, V::kFlying), view.clock().toSim_s(kT0 + 30.0 + give_way));
  EXPECT_DOUBLE_EQ(planUntil(kT0 + 31.0, V::kFlying), view.clock().toSim_s(kT0 + 31.0 + give_way))
      << "late to launch: from now";
  ASSERT_TRUE(table.offerState(stateOf(kT0 + 29.0, Vec3(0, 0, 2), msg::Phase::kNegotiating),
                               kT0 + 29.0, why))
      << why;
  ASSERT_TRUE(health.deafToMe(peer));
  EXPECT_FALSE(std::isfinite(planUntil(kT0 + 29.5, V::kLaunching)));
  EXPECT_FALSE(std::isfinite(planUntil(kT0 + 29.5, V::kFlying)));
}

/// A negotiation round is skipped when its inputs are the last round's. A waiting peer ranked
/// below stands at its start until its launch time, so when only that time moves the round runs
/// again: the start now binds for a different span.
TEST_F(TwoVehicles, ARoundRunsAgainWhenOnlyAWaitingPeerBelowMovesItsLaunch) {
  Negotiator negotiator{NegotiatorOptions{}, VehicleId(1)};
  const spline::BSpline mine = flight(Vec3(0, 5, 2), Vec3(20, 5, 2), 0.0, 20.0);
  negotiator.setBase(mine, {Vec3(0, 5, 2), Vec3(20, 5, 2)}, {0.0, 20.0});
  msg::Trajectory t = offerWaiting();
  std::string why;
  const auto round = [&] {
    NegotiationRound r;
    const std::vector<conflict::Obstruction> above = negotiator.obstructionsAbove(
        table, health, view, kT0, PeerObstructions::Viewer::kPlanning, &r);
    return negotiator.rescale(above, kT0 + 10.0, r);
  };
  const NegotiationRound first = round();
  ASSERT_EQ(first.rank, 1u) << "vehicle 2 is ranked below";
  EXPECT_FALSE(first.skipped);
  EXPECT_TRUE(round().skipped) << "nothing changed";
  t.launch_wall_s = kT0 + 40.0;
  t.revision = 2;
  ASSERT_TRUE(table.offer(t, kT0, why)) << why;
  EXPECT_FALSE(round().skipped) << "its start binds ten seconds longer";
  EXPECT_TRUE(round().skipped);
}

/// Vehicle 2's view of vehicle 1, which negotiates a flight from (0,0,2) to (20,0,2) and ranks
/// above it.
struct BelowANegotiatingPeer : TwoVehicles {
  BelowANegotiatingPeer() : TwoVehicles(1.0, VehicleId(2)) {}
  Negotiator negotiator{NegotiatorOptions{}, self};
  void SetUp() override {
    msg::Trajectory t = lineOf(kT0 + 30.0);
    t.vehicle = VehicleId(1);
    t.status = msg::TrajectoryStatus::kNegotiating;
    std::string why;
    ASSERT_TRUE(table.offer(t, kT0, why)) << why;
  }
  /// Ranks with this vehicle's base plan from a to b; returns its 1-based rank.
  std::size_t rankFlying(const Vec3& a, const Vec3& b) {
    negotiator.setBase(flight(a, b, 0.0, 20.0), {a, b}, {0.0, 20.0});
    NegotiationRound r;
    negotiator.obstructionsAbove(table, health, view, kT0, PeerObstructions::Viewer::kPlanning, &r);
    return r.rank;
  }
};

/// A swap along one line: vehicle 1 ranks above (a tie, the lower id) and passes this one's
/// start, where it waits. Vehicle 1 may be unable to settle until this one leaves, so a conflict
/// open at the launch is relaunched (the hold ranks first), not waited out.
TEST_F(BelowANegotiatingPeer, OneAboveThatPassesTheStartMayWaitForIt) {
  ASSERT_EQ(rankFlying(Vec3(20, 0, 2), Vec3(0, 0, 2)), 2u);
  EXPECT_FALSE(negotiator.aboveSettled());
  EXPECT_TRUE(negotiator.blocksAbove());
}

/// A crossing farther from this one's start than from vehicle 1's: vehicle 1 passes first and
/// nowhere near this one's start, so nothing it does waits for this one.
TEST_F(BelowANegotiatingPeer, OneAboveThatCrossesFarFromTheStartDoesNotWaitForIt) {
  ASSERT_EQ(rankFlying(Vec3(10, -15, 2), Vec3(10, 5, 2)), 2u);
  EXPECT_FALSE(negotiator.aboveSettled());
  EXPECT_EQ(negotiator.unsettledAbove(), VehicleId(1));
  EXPECT_FALSE(negotiator.blocksAbove());
}

/// Clock doubt is in wall seconds: at time scale 4 a vehicle covers 4 × v_max metres in each
/// of them, and the separation from a peer whose clock is uncertain widens by that much.
struct ClockDoubt : TwoVehicles {
  ClockDoubt() : TwoVehicles(4.0) {}
  /// Vehicle 2 publishes `t` (at time scale 4) and its states arrive 0.3 wall s after they were
  /// sent: too much for latency, too little to correct, so its clock is uncertain by 0.3 s less
  /// the latency floor. Returns the peer as reviewed at kT0 + 1.
  const Peer& offerLate(msg::Trajectory t, msg::Phase phase) {
    std::string why;
    t.time_scale = 4.0;
    EXPECT_TRUE(table.offer(t, kT0, why)) << why;
    Inbox in;
    for (int i = 0; i < 20; ++i) {
      const msg::VehicleState s = stateOf(kT0 + 0.05 * i, Vec3(0, 0, 2), phase);
      EXPECT_TRUE(table.offerState(s, s.sent_wall_s + 0.3, why)) << why;
      in.states.push_back(s);
    }
    health.review(in, table, kT0 + 1.0, true);
    return table.peers().at(VehicleId(2));
  }
};

TEST_F(ClockDoubt, WidensTheSeparationByWhatAVehicleCoversInItsWallSeconds) {
  const Peer& peer = offerLate(lineOf(kT0), msg::Phase::kFlying);
  const double doubt_wall_s = peer.clock.uncertainty_s();
  ASSERT_GT(doubt_wall_s, 0.1);
  ASSERT_EQ(health.clockCorrection_s(peer), 0.0);
  const std::vector<conflict::Obstruction> o = view.of(peer, kT0 + 1.0);
  // Where it moves, the doubt widens the separation; before it has surely left (its start less
  // the doubt, on this vehicle's simulated clock) it stands at its start, and once it has surely
  // arrived (its end plus the doubt) at its goal, whatever the clock: the bare separation binds.
  ASSERT_EQ(o.size(), 3u);
  const double doubt_sim_s = 4.0 * doubt_wall_s;
  const double start_sim_s = view.clock().toSim_s(kT0);
  EXPECT_NEAR(o[0].required_m, 1.0, 1e-9);
  EXPECT_TRUE(o[0].curve.eval(o[0].curve.tBegin()).isApprox(Vec3(0, 0, 2)));
  EXPECT_NEAR(o[0].binds_until_sim_s, start_sim_s - doubt_sim_s, 1e-9);
  EXPECT_NEAR(o[1].required_m, 1.0 + 4.0 * 1.0 * doubt_wall_s, 1e-9);
  EXPECT_NEAR(o[1].binds_from_sim_s, start_sim_s - doubt_sim_s, 1e-9);
  EXPECT_NEAR(o[1].binds_until_sim_s, start_sim_s + 20.0 + doubt_sim_s, 1e-9);
  EXPECT_NEAR(o[2].required_m, 1.0, 1e-9);
  EXPECT_TRUE(o[2].curve.eval(o[2].curve.tBegin()).isApprox(Vec3(20, 0, 2)));
  EXPECT_NEAR(o[2].binds_from_sim_s, start_sim_s + 20.0 + doubt_sim_s, 1e-9);
}

/// A vehicle waiting 1.4 m beside a peer whose clock is in doubt is clear of it until the peer
/// may have left: standing still, the peer is where it is whatever its clock says. (Kept 1 m +
/// the doubt apart, two vehicles 1.4 m apart at their starts under 300 ms of delivery delay could
/// not launch at all: the fifth delay sweep.)
TEST_F(ClockDoubt, AWaitingPeerIsKeptAtTheBareSeparationWhileItSurelyStands) {
  msg::Trajectory t = lineOf(kT0 + 30.0);
  t.status = msg::TrajectoryStatus::kNegotiating;
  const Peer& peer = offerLate(t, msg::Phase::kNegotiating);
  const double doubt_sim_s = 4.0 * peer.clock.uncertainty_s();
  ASSERT_GT(doubt_sim_s, 0.4);
  const double launch_sim_s = view.clock().toSim_s(kT0 + 30.0);
  // This vehicle hovers 1.4 m from the peer's start, over the peer's launch.
  const Vec3 beside(0, 1.4, 2);
  const spline::BSpline hover = spline::BSpline::constant(beside, 0.0, launch_sim_s + 10.0);
  for (const PeerObstructions::Viewer viewer :
       {PeerObstructions::Viewer::kPlanning, PeerObstructions::Viewer::kFlying}) {
    const std::vector<conflict::Obstruction> o = view.waiting(peer, kT0 + 29.5, viewer);
    ASSERT_FALSE(o.empty());
    EXPECT_NEAR(o.front().required_m, 1.0, 1e-9) << "its start, at the bare separation";
    // Until it may have left, nothing comes within the bare separation; after, its widened
    // flight does (it passes 1.4 m away, inside 1 m + the doubt).
    std::vector<conflict::Obstruction> before = o;
    for (conflict::Obstruction& b : before) {
      b.binds_until_sim_s = std::min(b.binds_until_sim_s, launch_sim_s - doubt_sim_s - 0.01);
    }
    EXPECT_FALSE(conflicts(hover, before));
    EXPECT_TRUE(conflicts(hover, o)) << "its flight binds once it may have left";
  }
}

}  // namespace
}  // namespace swarm::agent
