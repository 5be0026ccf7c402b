/// PeerHealth: silence and transport reports make a peer lost (once), a stall of this vehicle
/// is not silence, nor is a transport's report while the peer's states kept pace, deaf peers get
/// the trajectory again, heard lists and clock offsets.

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "swarm/agent/peer_health.h"

namespace swarm::agent {
namespace {

constexpr double kT0 = 1000.0;

msg::Trajectory trajectoryOf(std::uint32_t id, double now_s) {
  msg::Trajectory t;
  t.vehicle = VehicleId(id);
  t.revision = 1;
  t.launch_wall_s = now_s;
  t.start_wall_s = now_s;
  t.roadmap_digest = "d";
  t.control_points = std::vector<Vec3>(4, Vec3(id, 0, 2));
  t.knots = {0, 0, 0, 0, 1, 1, 1, 1};
  return t;
}

msg::VehicleState stateOf(std::uint32_t id, double sent_s, std::vector<VehicleId> heard) {
  msg::VehicleState s;
  s.vehicle = VehicleId(id);
  s.sent_wall_s = sent_s;
  s.heard = std::move(heard);
  return s;
}

struct Fixture : ::testing::Test {
  std::vector<std::string> lines;
  PeerTable table{VehicleId(1), "d"};
  PeerHealth health{VehicleId(1),
                    {VehicleId(1), VehicleId(2), VehicleId(3)},
                    PeerHealthOptions{},
                    [this](const std::string& level, const std::string& l) {
                      lines.push_back(level + ": " + l);
                    }};
  void offer(std::uint32_t id, double now) {
    std::string why;
    ASSERT_TRUE(table.offer(trajectoryOf(id, now), now, why)) << why;
  }
  void state(Inbox& in, std::uint32_t id, double sent, double now,
             std::vector<VehicleId> heard = {VehicleId(1)}) {
    std::string why;
    const msg::VehicleState s = stateOf(id, sent, std::move(heard));
    ASSERT_TRUE(table.offerState(s, now, why)) << why;
    in.states.push_back(s);
  }
  /// Vehicles 2 and 3 offered and both heard at t: the states, in an inbox.
  Inbox bothHeardAt(double t) {
    offer(2, t);
    offer(3, t);
    Inbox in;
    state(in, 2, t, t);
    state(in, 3, t, t);
    return in;
  }
  int count(const std::string& what) const {
    int n = 0;
    for (const std::string& l : lines) n += l.find(what) != std::string::npos;
    return n;
  }
};

/// A peer that starts listing this vehicle (or stops) ranks differently (cannotYield): the
/// review says the negotiation changed, once per change.
TEST_F(Fixture, PeerStartingOrStoppingToListThisVehicleChangesTheRanking) {
  offer(2, kT0);
  Inbox deaf;
  state(deaf, 2, kT0, kT0, {VehicleId(3)});
  EXPECT_TRUE(health.review(deaf, table, kT0, true).changed) << "became deaf to this vehicle";
  EXPECT_TRUE(health.cannotYield(table.peers().at(VehicleId(2))));
  Inbox still;
  state(still, 2, kT0 + 0.05, kT0 + 0.05, {VehicleId(3)});
  EXPECT_FALSE(health.review(still, table, kT0 + 0.05, true).changed);
  Inbox hears;
  state(hears, 2, kT0 + 0.1, kT0 + 0.1, {VehicleId(1), VehicleId(3)});
  EXPECT_TRUE(health.review(hears, table, kT0 + 0.1, true).changed) << "now lists this vehicle";
  EXPECT_FALSE(health.cannotYield(table.peers().at(VehicleId(2))));
  EXPECT_FALSE(health.review(hears, table, kT0 + 0.15, true).changed);
}

/// States that arrived during this vehicle's own stall (their arrival is stamped by the
/// transport, inside the stall) must not undo the silence the stall forgave.
TEST_F(Fixture, StatesThatArrivedDuringOwnStallDoNotMakeAPeerLost) {
  offer(2, kT0);
  Inbox first;
  state(first, 2, kT0, kT0);
  health.beginStep(kT0, table);
  health.review(first, table, kT0, true);
  health.beginStep(kT0 + 3.0, table);  // this loop stalled for 3 s
  Inbox during;
  state(during, 2, kT0 + 0.5, kT0 + 0.5);  // arrived 0.5 s into the stall
  EXPECT_FALSE(health.review(during, table, kT0 + 3.0, true).changed);
  EXPECT_FALSE(table.peers().at(VehicleId(2)).lost);
  EXPECT_EQ(count("lost liveliness"), 0);
}

TEST_F(Fixture, SilentPeerIsLostOnceAndHeardAgain) {
  const Inbox in = bothHeardAt(kT0);
  health.beginStep(kT0, table);
  EXPECT_FALSE(health.review(in, table, kT0, true).changed);
  // Vehicle 3 goes on talking, vehicle 2 falls silent.
  for (double t = kT0; t < kT0 + 1.5; t += 0.005) {
    health.beginStep(t, table);
    Inbox talk;
    state(talk, 3, t, t);
  }
  const HealthReview r = health.review({}, table, kT0 + 1.5, true);
  EXPECT_TRUE(r.changed);
  EXPECT_TRUE(table.peers().at(VehicleId(2)).lost);
  EXPECT_FALSE(health.review({}, table, kT0 + 1.6, true).changed);
  EXPECT_EQ(count("vehicle 2 lost liveliness"), 1);
  // Heard again: this vehicle republishes once for it.
  Inbox back;
  state(back, 2, kT0 + 2.0, kT0 + 2.0);
  EXPECT_TRUE(health.review(back, table, kT0 + 2.0, true).republish);
  EXPECT_FALSE(health.review(back, table, kT0 + 2.01, true).republish);
}

TEST_F(Fixture, OwnStallIsNotThePeersSilence) {
  offer(2, kT0);
  Inbox in;
  state(in, 2, kT0, kT0);
  health.beginStep(kT0, table);
  health.review(in, table, kT0, true);
  // This loop did not run for 3 s (a loaded machine): the peer was not heard because nobody
  // listened.
  health.beginStep(kT0 + 3.0, table);
  EXPECT_FALSE(health.review({}, table, kT0 + 3.0, true).changed);
  EXPECT_FALSE(table.peers().at(VehicleId(2)).lost);
}

/// Every peer silent at once is this vehicle's own reception stalling (its transport threads
/// starved while its loop ran: swarm64 saw thirteen peers "lost" in one millisecond) until it
/// lasts alone_silence_factor silences; then this vehicle is cut off from all, and they are lost.
TEST_F(Fixture, EveryPeerSilentAtOnceIsLostOnlyAfterTheLongerSilence) {
  offer(2, kT0);
  offer(3, kT0);
  Inbox in;
  state(in, 2, kT0, kT0);
  state(in, 3, kT0 + 0.2, kT0 + 0.2);
  const double alone_s = PeerHealthOptions{}.alone_silence_factor * 1.0;
  double t = kT0;
  for (; t < kT0 + alone_s - 0.1; t += 0.005) health.beginStep(t, table);
  EXPECT_FALSE(health.review(in, table, t, true).changed);
  EXPECT_FALSE(table.peers().at(VehicleId(2)).lost);
  EXPECT_FALSE(table.peers().at(VehicleId(3)).lost);
  for (; t < kT0 + alone_s + 0.1; t += 0.005) health.beginStep(t, table);
  EXPECT_TRUE(health.review({}, table, t, true).changed);
  EXPECT_TRUE(table.peers().at(VehicleId(2)).lost);
  EXPECT_FALSE(table.peers().at(VehicleId(3)).lost) << "heard 0.2 s later";
  for (; t < kT0 + alone_s + 0.3; t += 0.005) health.beginStep(t, table);
  health.review({}, table, t, true);
  EXPECT_TRUE(table.peers().at(VehicleId(3)).lost);
}

TEST_F(Fixture, TransportReportMakesLost) {
  offer(3, kT0);
  Inbox in;
  in.lost_vehicles.push_back(VehicleId(3));
  EXPECT_TRUE(health.review(in, table, kT0, true).changed);
  EXPECT_TRUE(table.peers().at(VehicleId(3)).lost);
  EXPECT_TRUE(health.cannotYield(table.peers().at(VehicleId(3))));
}

/// A transport's report of a lapsed writer is believed only when the peer's states stopped too:
/// a receiver whose own DDS threads stalled hears every writer lapse at once, while the states
/// it last received from them were as fresh as anyone's.
TEST_F(Fixture, ALapseReportedWhileTheStatesKeptPaceIsNoLoss) {
  health.review(bothHeardAt(kT0), table, kT0, true);
  Inbox burst;
  burst.lost_vehicles = {VehicleId(2), VehicleId(3)};
  EXPECT_FALSE(health.review(burst, table, kT0 + 0.1, true).changed);
  EXPECT_FALSE(table.peers().at(VehicleId(2)).lost);
  EXPECT_FALSE(table.peers().at(VehicleId(3)).lost);
  // Vehicle 3 is heard on, vehicle 2 not since kT0: its lapse half a silence later is believed.
  Inbox later;
  state(later, 3, kT0 + 0.6, kT0 + 0.6);
  later.lost_vehicles = {VehicleId(2)};
  EXPECT_TRUE(health.review(later, table, kT0 + 0.6, true).changed);
  EXPECT_TRUE(table.peers().at(VehicleId(2)).lost);
  EXPECT_FALSE(table.peers().at(VehicleId(3)).lost);
}

TEST_F(Fixture, DeafPeerGetsTheTrajectoryAgainAfterASecond) {
  offer(2, kT0);
  Inbox in;
  state(in, 2, kT0, kT0, {});
  const Peer& p = table.peers().at(VehicleId(2));
  EXPECT_TRUE(health.deafToMe(p));
  EXPECT_TRUE(health.cannotYield(p));
  EXPECT_FALSE(health.review(in, table, kT0, true).republish);
  EXPECT_FALSE(health.review({}, table, kT0 + 0.5, true).republish);
  EXPECT_TRUE(health.review({}, table, kT0 + 1.0, true).republish);
  // Nothing published: nothing to send again.
  EXPECT_FALSE(health.review({}, table, kT0 + 3.0, false).republish);
}

TEST_F(Fixture, HeardListsAndVehiclesHeardOnlyByOthers) {
  offer(2, kT0);
  Inbox in;
  state(in, 2, kT0, kT0, {VehicleId(1), VehicleId(3)});
  EXPECT_EQ(health.heardList(table), std::vector<VehicleId>{VehicleId(2)});
  EXPECT_EQ(health.neverHeard(table), std::vector<VehicleId>{VehicleId(3)});
  const auto unheard = health.heardOnlyByOthers(table);
  ASSERT_TRUE(unheard);
  EXPECT_EQ(unheard->first, VehicleId(3));
  EXPECT_EQ(unheard->second, VehicleId(2));
  offer(3, kT0);
  EXPECT_FALSE(health.heardOnlyByOthers(table));
}

TEST_F(Fixture, ClockOffsetIsLoggedOnceAndWidensDistrust) {
  offer(2, kT0);
  Inbox in;
  for (int i = 0; i < 20; ++i) state(in, 2, kT0 + 0.05 * i - 2.0, kT0 + 0.05 * i + 0.001);
  EXPECT_TRUE(health.review(in, table, kT0 + 1.0, true).changed);
  EXPECT_FALSE(health.review({}, table, kT0 + 1.1, true).changed);
  EXPECT_EQ(count("CLOCK OFFSET: vehicle 2"), 1);
  const Peer& p = table.peers().at(VehicleId(2));
  EXPECT_NEAR(health.clockCorrection_s(p), 2.001, 1e-9);
  EXPECT_NEAR(health.separationFrom(p, 1.0, 2.0), 1.25, 1e-9);
}

TEST_F(Fixture, UncertainClockWidensTheSeparationInsteadOfShifting) {
  offer(2, kT0);
  Inbox in;
  for (int i = 0; i < 20; ++i) state(in, 2, kT0 + 0.05 * i, kT0 + 0.05 * i + 0.3);
  health.review(in, table, kT0 + 1.0, true);
  const Peer& p = table.peers().at(VehicleId(2));
  EXPECT_EQ(health.clockCorrection_s(p), 0.0);
  EXPECT_NEAR(health.separationFrom(p, 1.0, 2.0), 1.4, 1e-9);
  EXPECT_EQ(count("CLOCK OFFSET"), 0);
}

TEST(PeerHealthOptions, BadValuesAreNamed) {
  PeerHealthOptions o;
  o.peer_silence_wall_s = 0.0;
  try {
    o.validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("peer_silence_wall_s"), std::string::npos);
  }
  o = PeerHealthOptions{};
  o.alone_silence_factor = 0.5;  // cut off from all would be lost sooner than one alone
  try {
    o.validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("alone_silence_factor"), std::string::npos);
  }
}

}  // namespace
}  // namespace swarm::agent
