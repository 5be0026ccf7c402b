/// Membership and SenderBinding: a stranger never makes a peer but its reported motion is an
/// obstacle; one participant per vehicle id, released when its liveliness is lost; second
/// writers counted and logged once.

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "swarm/agent/membership.h"
#include "swarm/agent/obstacle_tracker.h"
#include "swarm/agent/sender_binding.h"

namespace swarm::agent {
namespace {

constexpr double kT0 = 1000.0;

/// A straight line from (0, y, 2) to (10, y, 2) over 10 simulated seconds from start_s.
msg::Trajectory lineOf(std::uint32_t id, double start_s, double y = 0.0) {
  msg::Trajectory t;
  t.vehicle = VehicleId(id);
  t.revision = 1;
  t.launch_wall_s = start_s;
  t.start_wall_s = start_s;
  t.time_scale = 1.0;
  t.roadmap_digest = "d";
  t.degree = 3;
  // Evenly spaced control points on a clamped cubic: uniform motion along the line.
  t.control_points = {Vec3(0, y, 2), Vec3(10.0 / 3, y, 2), Vec3(20.0 / 3, y, 2), Vec3(10, y, 2)};
  t.knots = {0, 0, 0, 0, 10, 10, 10, 10};
  return t;
}

msg::VehicleState stateOf(std::uint32_t id, const Vec3& p) {
  msg::VehicleState s;
  s.vehicle = VehicleId(id);
  s.sent_wall_s = kT0;
  s.position_m = p;
  s.velocity_mps_wall = Vec3(0, 2, 0);
  return s;
}

struct MembershipTest : ::testing::Test {
  std::vector<std::string> lines;
  LogFn log = [this](const std::string& level, const std::string& l) {
    lines.push_back(level + ": " + l);
  };
  Membership closed{MembershipOptions{}, {VehicleId(1), VehicleId(2)}, log};
  SimClock clock{2.0};
};

TEST_F(MembershipTest, ClosedAdmitsOnlyTheRosterAndNeverIdZero) {
  EXPECT_TRUE(closed.admits(VehicleId(1)));
  EXPECT_FALSE(closed.admits(VehicleId(99)));
  EXPECT_FALSE(closed.admits(VehicleId(0)));
  MembershipOptions open;
  open.mode = config::MembershipMode::kOpen;
  const Membership m(open, {VehicleId(1)}, log);
  EXPECT_TRUE(m.admits(VehicleId(99)));
  EXPECT_FALSE(m.admits(VehicleId(0)));
}

TEST_F(MembershipTest, StrangersAreScreenedOutAndBecomeMovingObstacles) {
  Inbox in;
  in.trajectories = {lineOf(1, kT0), lineOf(99, kT0 - 5.0), lineOf(99, kT0 - 4.0), lineOf(0, kT0)};
  in.trajectory_writers = {"w1", "w99", "w99", "w0"};
  in.states = {stateOf(109, Vec3(3, 4, 5)), stateOf(2, Vec3(1, 1, 1))};
  in.state_writers = {"s109", "s2"};
  in.state_ages_wall_s = {0.25, 0.5};
  in.lost_vehicles = {VehicleId(99), VehicleId(2)};
  const std::vector<msg::Obstacle> obstacles = closed.screen(in, kT0, clock);

  ASSERT_EQ(in.trajectories.size(), 1u);
  EXPECT_EQ(in.trajectories[0].vehicle, VehicleId(1));
  EXPECT_EQ(in.trajectory_writers, std::vector<std::string>{"w1"});
  ASSERT_EQ(in.states.size(), 1u);
  EXPECT_EQ(in.states[0].vehicle, VehicleId(2));
  EXPECT_EQ(in.state_writers, std::vector<std::string>{"s2"});
  EXPECT_EQ(in.state_ages_wall_s, std::vector<double>{0.5}) << "ages stay with their states";
  EXPECT_EQ(in.lost_vehicles, std::vector<VehicleId>{VehicleId(2)});
  EXPECT_EQ(closed.counters().unknown_vehicle, 4u) << "three trajectories, one state";

  // 0, 99 (its latest trajectory only) and 109.
  ASSERT_EQ(obstacles.size(), 3u);
  const msg::Obstacle* o99 = nullptr;
  const msg::Obstacle* o109 = nullptr;
  for (const msg::Obstacle& o : obstacles) {
    EXPECT_EQ(o.kind, msg::ObstacleKind::kDynamic);
    EXPECT_EQ(o.observed_wall_s, kT0);
    EXPECT_GT(o.lifetime_wall_s, 0.0) << "a silent stranger is forgotten";
    EXPECT_NE(o.id & kStrangerObstacleIdBit, 0u);
    if (o.id == (kStrangerObstacleIdBit | 99u)) o99 = &o;
    if (o.id == (kStrangerObstacleIdBit | 109u)) o109 = &o;
  }
  ASSERT_NE(o99, nullptr);
  // Started 4 wall s ago at time scale 1: 4 m along, 1 m per (its) simulated second, which is
  // half a metre per simulated second of this vehicle (time scale 2).
  EXPECT_NEAR(o99->position_m.x(), 4.0, 1e-9);
  EXPECT_NEAR(o99->velocity_mps.x(), 0.5, 1e-9);
  ASSERT_NE(o109, nullptr);
  EXPECT_EQ(o109->position_m, Vec3(3, 4, 5));
  EXPECT_NEAR(o109->velocity_mps.y(), 1.0, 1e-9) << "2 m per wall s at time scale 2";

  int logged = 0;
  for (const std::string& l : lines) logged += l.find("not a member of this swarm") != l.npos;
  EXPECT_EQ(logged, 3) << "once per stranger";
}

/// Validation comes before membership (as in the monitor): a malformed sample is no stranger's
/// motion and stays in the inbox, whatever id it claims, for the peer table to reject.
TEST_F(MembershipTest, ParkedStrangerStandsStillAndMalformedSamplesAreLeftForValidation) {
  Inbox in;
  in.trajectories = {lineOf(99, kT0 - 50.0)};
  msg::Trajectory bad = lineOf(98, kT0);
  bad.knots = {0, 0, 0, 0, 10, 10, 10, 5};
  in.trajectories.push_back(bad);
  in.trajectory_writers = {"w99", "w98"};
  msg::VehicleState nan_state = stateOf(97, Vec3(std::nan(""), 0, 0));
  in.states = {nan_state};
  in.state_writers = {"s97"};
  in.state_ages_wall_s = {0.0};
  const std::vector<msg::Obstacle> obstacles = closed.screen(in, kT0, clock);
  ASSERT_EQ(obstacles.size(), 1u);
  EXPECT_NEAR((obstacles[0].position_m - Vec3(10, 0, 2)).norm(), 0.0, 1e-9);
  EXPECT_EQ(obstacles[0].velocity_mps, Vec3::Zero());
  EXPECT_EQ(closed.counters().unknown_vehicle, 1u) << "only the well-formed stranger";
  ASSERT_EQ(in.trajectories.size(), 1u);
  EXPECT_EQ(in.trajectories[0].vehicle, VehicleId(98));
  EXPECT_EQ(in.trajectory_writers, std::vector<std::string>{"w98"});
  ASSERT_EQ(in.states.size(), 1u);
  EXPECT_EQ(in.states[0].vehicle, VehicleId(97));
  EXPECT_EQ(in.state_writers, std::vector<std::string>{"s97"});
}

TEST_F(MembershipTest, StrangerIsAvoidedWhileItSpeaksAndForgottenAfterItsLifetime) {
  config::Scenario scenario = config::parseScenario(R"(
name: strangers
bounds: {min: [0, -5, 0], max: [20, 5, 5]}
obstacles: []
vehicle_limits: {size_m: 0.3, v_max_mps: 1.0, a_max_mps2: 1.0, reaction_time_s: 0.1}
roadmap: {seed: 1, samples: 50, k_neighbours: 6, max_edge_length_m: 4.0}
separation_m: 1.0
vehicles:
  - {id: 1, start: [1, 0, 2], goal: [18, 0, 2]}
)",
                                                    "strangers");
  plan::World world(scenario);
  ObstacleTracker tracker({}, log);
  Inbox in;
  in.trajectories = {lineOf(99, kT0 - 4.0)};
  const std::vector<msg::Obstacle> seen = closed.screen(in, kT0, clock);
  EXPECT_TRUE(tracker.ingest(seen, world).changed);
  const std::vector<conflict::Obstruction> now =
      tracker.obstructions(kT0 + 0.5, clock, world.bounds(), 0.2);
  ASSERT_EQ(now.size(), 1u);
  EXPECT_EQ(now[0].id.value(), kObstacleIdBit | kStrangerObstacleIdBit | 99u);
  const double lifetime = MembershipOptions{}.stranger_lifetime_wall_s;
  EXPECT_TRUE(tracker.obstructions(kT0 + lifetime + 0.1, clock, world.bounds(), 0.2).empty())
      << "a stranger gone silent is forgotten";
}

TEST_F(MembershipTest, SecondWritersAreCountedAndLoggedOnce) {
  Inbox in;
  in.duplicate_writers = {{VehicleId(2), "trajectory", "g.9", "g"},
                          {VehicleId(2), "state", "g.9", "g"},
                          {VehicleId(2), "trajectory", "h.9", "g"}};
  closed.screen(in, kT0, clock);
  EXPECT_EQ(closed.counters().duplicate_writer, 3u);
  int logged = 0;
  for (const std::string& l : lines) logged += l.find("two writers claim vehicle 2") != l.npos;
  EXPECT_EQ(logged, 2) << "once per writer";
}

TEST_F(MembershipTest, PartitionMismatchesAreCountedAndLoggedOncePerWriter) {
  Inbox in;
  in.partition_mismatches = {{VehicleId(2), "trajectory", "g.9", "vehicle_3"},
                             {VehicleId(2), "trajectory", "g.9", "vehicle_3"},
                             {VehicleId(2), "state", "h.9", "vehicle_3"}};
  closed.screen(in, kT0, clock);
  EXPECT_EQ(closed.counters().partition_mismatch, 3u);
  EXPECT_EQ(closed.counters().duplicate_writer, 0u);
  int logged = 0;
  for (const std::string& l : lines) logged += l.find("partition mismatch") != l.npos;
  EXPECT_EQ(logged, 2) << "once per writer";
}

TEST(MembershipOptions, ValidateNamesTheField) {
  MembershipOptions o;
  o.stranger_lifetime_wall_s = 0.0;
  EXPECT_THROW(o.validate(), std::invalid_argument);
  o = MembershipOptions{};
  o.stranger_radius_m = -1.0;
  try {
    o.validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("stranger_radius_m"), std::string::npos);
  }
}

/// A bound sender silent for the limit is named, so a new claimant may release it; one heard
/// lately, or one that said it finished, is not.
TEST(SenderBinding, OnlyASilentUnfinishedSenderIsNamedSilent) {
  SenderBinding b;
  EXPECT_FALSE(b.silentSender(VehicleId(3), 100.0, 5.0)) << "nobody bound";
  ASSERT_TRUE(b.claim(VehicleId(3), "real"));
  b.heard(VehicleId(3), 100.0);
  EXPECT_FALSE(b.silentSender(VehicleId(3), 104.0, 5.0)) << "heard 4 s ago";
  EXPECT_EQ(b.silentSender(VehicleId(3), 106.0, 5.0), "real");
  b.heard(VehicleId(3), 105.5);
  EXPECT_FALSE(b.silentSender(VehicleId(3), 106.0, 5.0)) << "heard again";
  b.markFinished(VehicleId(3));
  EXPECT_FALSE(b.silentSender(VehicleId(3), 200.0, 5.0)) << "it said it arrived";
}

TEST(SenderBinding, FirstSenderHoldsTheIdUntilItsLivelinessIsLost) {
  SenderBinding b;
  EXPECT_TRUE(b.claim(VehicleId(3), "real"));
  EXPECT_TRUE(b.claim(VehicleId(3), "real"));
  EXPECT_FALSE(b.claim(VehicleId(3), "spoof"));
  EXPECT_EQ(b.boundTo(VehicleId(3)), "real");
  // The spoof leaving changes nothing; the real one lost frees the id.
  EXPECT_TRUE(b.release("spoof", false).empty());
  const std::vector<SenderBinding::Release> r = b.release("real", false);
  ASSERT_EQ(r.size(), 1u);
  EXPECT_FALSE(r[0].successor);
  EXPECT_FALSE(b.boundTo(VehicleId(3)));
  EXPECT_TRUE(b.claim(VehicleId(3), "restarted"));
}

TEST(SenderBinding, RestartedSenderHeardAtOnceWhenTheOldOneIsLost) {
  SenderBinding b;
  ASSERT_TRUE(b.claim(VehicleId(3), "old"));
  ASSERT_FALSE(b.claim(VehicleId(3), "new"));
  b.keepRefused(lineOf(3, kT0), "new", "new.1");
  const std::vector<SenderBinding::Release> r = b.release("old", false);
  ASSERT_EQ(r.size(), 1u);
  ASSERT_TRUE(r[0].successor);
  EXPECT_EQ(r[0].successor->vehicle, VehicleId(3));
  EXPECT_EQ(r[0].successor_writer, "new.1");
  EXPECT_EQ(b.boundTo(VehicleId(3)), "new");
  EXPECT_FALSE(b.claim(VehicleId(3), "old"));
}

/// A secured vehicle that rejoined speaks from a new participant while its old one lingers:
/// the new one takes the id at once, the old one stays refused (no taking turns), and the old
/// one's later liveliness loss frees nothing.
TEST(SenderBinding, HandOverGivesTheIdToTheIdentitysNewSenderForGood) {
  SenderBinding b;
  ASSERT_TRUE(b.claim(VehicleId(5), "old"));
  b.heard(VehicleId(5), 100.0);
  b.markFinished(VehicleId(5));
  ASSERT_FALSE(b.claim(VehicleId(5), "new"));
  b.keepRefused(lineOf(5, kT0), "new", "new.1");
  EXPECT_TRUE(b.handOver(VehicleId(5), "new"));
  EXPECT_EQ(b.boundTo(VehicleId(5)), "new");
  EXPECT_TRUE(b.claim(VehicleId(5), "new"));
  EXPECT_TRUE(b.superseded(VehicleId(5), "old"));
  EXPECT_FALSE(b.superseded(VehicleId(5), "new"));
  EXPECT_FALSE(b.claim(VehicleId(5), "old"));
  EXPECT_FALSE(b.handOver(VehicleId(5), "old")) << "the replaced sender cannot take it back";
  EXPECT_EQ(b.boundTo(VehicleId(5)), "new");
  EXPECT_TRUE(b.release("old", false).empty()) << "the old sender holds nothing any more";
  // What the old sender said (finished, heard) is not the new one's: silent after the limit.
  b.heard(VehicleId(5), 200.0);
  EXPECT_EQ(b.silentSender(VehicleId(5), 206.0, 5.0), "new");
  // The new sender's own loss frees the id with no successor kept from before the hand-over.
  const std::vector<SenderBinding::Release> r = b.release("new", false);
  ASSERT_EQ(r.size(), 1u);
  EXPECT_FALSE(r[0].successor);
  EXPECT_FALSE(b.boundTo(VehicleId(5)));
  // A free id handed over is simply bound.
  EXPECT_TRUE(b.handOver(VehicleId(6), "first"));
  EXPECT_EQ(b.boundTo(VehicleId(6)), "first");
}

TEST(SenderBinding, FinishedVehicleKeepsItsIdWhenItLeavesInOrder) {
  SenderBinding b;
  ASSERT_TRUE(b.claim(VehicleId(3), "real"));
  ASSERT_TRUE(b.claim(VehicleId(4), "real4"));
  b.markFinished(VehicleId(3));
  ASSERT_FALSE(b.claim(VehicleId(3), "spoof"));
  b.keepRefused(lineOf(3, kT0), "spoof", "spoof.1");
  EXPECT_TRUE(b.release("real", true).empty()) << "arrived, left: nobody speaks for it later";
  EXPECT_FALSE(b.claim(VehicleId(3), "spoof"));
  // A vehicle that left in order without finishing (a rejoin) frees its id.
  EXPECT_EQ(b.release("real4", true).size(), 1u);
  EXPECT_TRUE(b.claim(VehicleId(4), "rejoined"));
}

}  // namespace
}  // namespace swarm::agent
