#include "swarm/monitor/flight_recorder.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <sstream>

#include "swarm/msg/validate.h"

namespace swarm::monitor {
namespace {

/// A wall along y 0..1, four vehicles, time scale 2, and two scripted obstacles:
/// 100, a static sphere r 0.5 at (5,5,2) from 10 simulated seconds (wall epoch + 5);
/// 200, a dynamic sphere r 0.5 from (15,3,2) moving +y at 1 m per simulated second from 4 to
/// 12 simulated seconds (wall epoch + 2 .. epoch + 6), so its centre is at
/// y = 3 + 2·(t − epoch − 2) in wall time.
constexpr const char* kScenario = R"(
name: referee
bounds: {min: [0, 0, 0], max: [20, 12, 5]}
obstacles:
  - box: {min: [0, 0, 0], max: [20, 1, 5]}
obstacle_point_spacing_m: 0.5
vehicle_limits: {size_m: 0.3, v_max_mps: 1.0, a_max_mps2: 1.0, reaction_time_s: 0.1}
roadmap: {seed: 1, samples: 60, k_neighbours: 6, max_edge_length_m: 6.0}
separation_m: 1.0
runtime: {time_scale: 2.0}
scripted_obstacles:
  - {id: 100, kind: static, appear_at_s: 10.0, shape: {sphere: {center: [5, 5, 2], radius_m: 0.5}}}
  - {id: 200, kind: dynamic, appear_at_s: 4.0, vanish_at_s: 12.0, velocity_mps: [0, 1, 0],
     shape: {sphere: {center: [15, 3, 2], radius_m: 0.5}}}
vehicles:
  - {id: 1, start: [1, 5, 2], goal: [18, 5, 2]}
  - {id: 2, start: [1, 9, 2], goal: [18, 9, 2]}
  - {id: 3, start: [1, 11, 2], goal: [18, 11, 2]}
  - {id: 4, start: [1, 7, 2], goal: [18, 7, 2]}
)";
constexpr double kEpoch = 1000.0;

struct Fixture : ::testing::Test {
  config::Scenario scenario = config::parseScenario(kScenario, "referee.yaml");
  plan::World world{scenario};
  std::ostringstream out;
  std::vector<std::string> logs;
  MonitorOptions options;
  std::unique_ptr<FlightRecorder> rec;

  void start() {
    rec = std::make_unique<FlightRecorder>(
        scenario, world, out, [](const msg::Trajectory&) { return std::size_t{100}; }, 990.0,
        options,
        [this](const std::string& level, const std::string& line) {
          logs.push_back(level + ": " + line);
        });
  }
  void SetUp() override { start(); }

  msg::Trajectory committed(std::uint32_t id, double launch_s) const {
    msg::Trajectory t;
    t.vehicle = VehicleId(id);
    t.revision = 1;
    t.launch_wall_s = launch_s;
    t.start_wall_s = launch_s;
    t.time_scale = scenario.runtime.time_scale;
    t.roadmap_digest = world.digest();
    t.control_points.assign(4, scenario.vehicle(VehicleId(id))->start_m);
    t.knots = {0, 0, 0, 0, 1, 1, 1, 1};
    t.status = msg::TrajectoryStatus::kCommitted;
    return t;
  }
  static msg::VehicleState state(std::uint32_t id, double t_s, const Vec3& p,
                                 const Vec3& v = Vec3::Zero(),
                                 msg::Phase phase = msg::Phase::kFlying) {
    msg::VehicleState s;
    s.vehicle = VehicleId(id);
    s.sent_wall_s = t_s;
    s.position_m = p;
    s.velocity_mps_wall = v;
    s.phase = phase;
    return s;
  }
  void feed(const msg::VehicleState& s, double recv_s) {
    agent::Inbox in;
    in.states.push_back(s);
    rec->ingest(in, recv_s);
  }
  void feed(const msg::Trajectory& t, double recv_s) {
    agent::Inbox in;
    in.trajectories.push_back(t);
    rec->ingest(in, recv_s);
  }
  std::vector<nlohmann::json> lines(const std::string& type) const {
    std::vector<nlohmann::json> v;
    std::istringstream in(out.str());
    for (std::string l; std::getline(in, l);) {
      auto j = nlohmann::json::parse(l);
      if (j["type"] == type) v.push_back(j);
    }
    return v;
  }
};

TEST_F(Fixture, PartitionMismatchesAreCountedAndDroppedWithTheirSender) {
  agent::Inbox in;
  in.trajectories = {committed(2, kEpoch)};
  in.trajectory_writers = {"p2|t"};
  in.partition_mismatches = {{VehicleId(2), "trajectory", "p3|t", "vehicle_3"},
                             {VehicleId(2), "state", "p3|s", "vehicle_3"}};
  rec->ingest(in, kEpoch);
  const RunReport r = rec->report(kEpoch + 1.0);
  EXPECT_EQ(r.trajectory_messages, 1u) << "only vehicle 2's own writer is recorded";
  EXPECT_EQ(r.partition_mismatch_messages, 2u);
  EXPECT_EQ(r.duplicate_writer_messages, 0u);
  EXPECT_EQ(r.dropped_messages.by_sender.at("vehicle 2 (writer p3|t)"), 1u);
  EXPECT_EQ(r.dropped_messages.by_reason.at("writer in partition vehicle_3 may not speak for "
                                            "vehicle 2"),
            2u);
  RunReport back;
  from_json(nlohmann::json(r), back);
  EXPECT_EQ(back.partition_mismatch_messages, 2u);
}

TEST_F(Fixture, SecondWritersAreListedApartAndDroppedSendersNamed) {
  agent::Inbox in;
  msg::Trajectory stranger = committed(1, kEpoch);
  stranger.vehicle = VehicleId(9);
  in.trajectories = {committed(1, kEpoch), stranger};
  in.trajectory_writers = {"p1|t", "p9|t"};
  in.duplicate_writers = {{VehicleId(1), "trajectory", "px|t", "p1"},
                          {VehicleId(1), "state", "px|s", "p1"},
                          {VehicleId(1), "trajectory", "px|t", "p1"}};
  rec->ingest(in, kEpoch);
  const RunReport r = rec->report(kEpoch + 1.0);
  EXPECT_EQ(r.trajectory_messages, 1u) << "only vehicle 1's own writer is recorded";
  EXPECT_EQ(r.per_vehicle.at(VehicleId(1)).trajectory_messages, 1u);
  EXPECT_EQ(r.unknown_vehicle_messages, 1u);
  EXPECT_EQ(r.duplicate_writer_messages, 3u);
  ASSERT_EQ(r.duplicate_writers.size(), 2u);
  EXPECT_EQ(r.duplicate_writers[0].vehicle, VehicleId(1));
  EXPECT_EQ(r.duplicate_writers[0].sender, "px|s");
  EXPECT_EQ(r.duplicate_writers[0].bound_sender, "p1");
  EXPECT_EQ(r.duplicate_writers[0].messages, 1u);
  EXPECT_EQ(r.duplicate_writers[1].sender, "px|t");
  EXPECT_EQ(r.duplicate_writers[1].messages, 2u);
  EXPECT_EQ(r.dropped_messages.by_sender.at("vehicle 9 (writer p9|t)"), 1u);
  EXPECT_EQ(r.dropped_messages.by_sender.at("vehicle 1 (writer px|t)"), 2u);
  EXPECT_EQ(r.dropped_messages.by_reason.at("two writers claim vehicle 1"), 3u);
  // The report round-trips with the new keys.
  RunReport back;
  from_json(nlohmann::json(r), back);
  ASSERT_EQ(back.duplicate_writers.size(), 2u);
  EXPECT_EQ(back.duplicate_writers[1].messages, 2u);
  EXPECT_EQ(back.duplicate_writer_messages, 3u);
  int events = 0;
  for (const nlohmann::json& e : lines("event")) {
    events += e["reason"] == "two writers claim vehicle 1";
  }
  EXPECT_EQ(events, 2) << "one event per sender (rate-limited)";
}

/// The three causes of a refused sample, each from its own sender, land each in its own list
/// with that sender's GUID and nowhere else (issue 15, item 4).
TEST_F(Fixture, RejectedUnknownAndSecondWriterSendersAreListedApart) {
  agent::Inbox in;
  msg::Trajectory malformed = committed(2, kEpoch);
  malformed.degree = 0;
  in.trajectories = {committed(1, kEpoch), malformed};
  in.trajectory_writers = {"p1|t", "pbad|t"};
  in.states = {state(99, kEpoch, Vec3(1, 3, 2))};
  in.state_writers = {"p99|s"};
  in.duplicate_writers = {{VehicleId(1), "trajectory", "px|t", "p1"}};
  msg::Obstacle bad_obstacle;
  bad_obstacle.id = 55;
  in.obstacles = {bad_obstacle};
  rec->ingest(in, kEpoch);
  const RunReport r = rec->report(kEpoch + 1.0);
  EXPECT_EQ(r.trajectory_messages, 1u) << "only vehicle 1's own writer is recorded";

  const auto expectOnly = [](const std::vector<DroppedSender>& list,
                             const std::vector<DroppedSender>& want, const char* name) {
    ASSERT_EQ(list.size(), want.size()) << name;
    for (std::size_t i = 0; i < want.size(); ++i) {
      EXPECT_EQ(list[i].kind, want[i].kind) << name << "[" << i << "]";
      EXPECT_EQ(list[i].id, want[i].id) << name << "[" << i << "]";
      EXPECT_EQ(list[i].sender, want[i].sender) << name << "[" << i << "]";
      EXPECT_EQ(list[i].messages, want[i].messages) << name << "[" << i << "]";
    }
  };
  // Obstacles come with no writer GUID from the transport.
  expectOnly(r.rejected_senders, {{"obstacle", 55, "", 1}, {"trajectory", 2, "pbad|t", 1}},
             "rejected_senders");
  EXPECT_EQ(r.rejected_messages, 2u);
  expectOnly(r.unknown_vehicle_senders, {{"state", 99, "p99|s", 1}}, "unknown_vehicle_senders");
  EXPECT_EQ(r.unknown_vehicle_messages, 1u);
  ASSERT_EQ(r.duplicate_writers.size(), 1u);
  EXPECT_EQ(r.duplicate_writers[0].vehicle, VehicleId(1));
  EXPECT_EQ(r.duplicate_writers[0].sender, "px|t");
  EXPECT_EQ(r.duplicate_writers[0].bound_sender, "p1");
  EXPECT_EQ(r.duplicate_writers[0].messages, 1u);
  EXPECT_EQ(r.duplicate_writer_messages, 1u);

  // report.json carries the lists as they are.
  RunReport back;
  from_json(nlohmann::json(r), back);
  expectOnly(back.rejected_senders, r.rejected_senders, "rejected_senders read back");
  expectOnly(back.unknown_vehicle_senders, r.unknown_vehicle_senders,
             "unknown_vehicle_senders read back");
  nlohmann::json broken = r;
  broken["unknown_vehicle_senders"][0].erase("sender");
  try {
    from_json(broken, back);
    FAIL() << "read a sender list entry without its sender";
  } catch (const RunReportError& e) {
    EXPECT_NE(std::string(e.what()).find("unknown_vehicle_senders[0].sender"), std::string::npos)
        << e.what();
  }
}

TEST_F(Fixture, AVehicleHeardByTheOthersButNotByTheMonitorIsNamed) {
  EXPECT_FALSE(rec->heardOnlyByVehicles(kEpoch));
  // Vehicle 1 holds the trajectories of 2 and of 9 (not in the scenario); the monitor has heard
  // only vehicle 1.
  msg::VehicleState s = state(1, kEpoch, Vec3(1, 5, 2));
  s.heard = {VehicleId(2), VehicleId(9)};
  feed(s, kEpoch);
  ASSERT_TRUE(rec->heardOnlyByVehicles(kEpoch));
  EXPECT_EQ(*rec->heardOnlyByVehicles(kEpoch), VehicleId(2));
  feed(state(2, kEpoch + 0.1, Vec3(1, 9, 2)), kEpoch + 0.1);
  EXPECT_FALSE(rec->heardOnlyByVehicles(kEpoch + 0.1));
}

/// Vehicle 2 rejoined the domain as a new participant the monitor never matched (a secured
/// handshake that did not complete): the monitor heard it before, hears nothing now, and
/// vehicle 1 still hears it. Once it has been silent for kSilentWall_s it is named.
TEST_F(Fixture, AVehicleSilentHereButHeardByTheOthersIsNamed) {
  const double silent = FlightRecorder::kSilentWall_s;
  feed(state(2, kEpoch, Vec3(1, 9, 2)), kEpoch);
  for (double t = kEpoch; t <= kEpoch + 2.0 * silent; t += 0.5) {
    msg::VehicleState s = state(1, t, Vec3(1, 5, 2));
    s.heard = {VehicleId(2)};
    feed(s, t);
    if (t <= kEpoch + silent) {
      EXPECT_FALSE(rec->heardOnlyByVehicles(t)) << t - kEpoch;
    } else {
      ASSERT_TRUE(rec->heardOnlyByVehicles(t)) << t - kEpoch;
      EXPECT_EQ(*rec->heardOnlyByVehicles(t), VehicleId(2));
    }
  }
  // Silent because it arrived and left: nothing is missing.
  msg::VehicleState arrived = state(2, kEpoch + 3.0 * silent, Vec3(1, 9, 2));
  arrived.phase = msg::Phase::kArrived;
  feed(arrived, kEpoch + 3.0 * silent);
  msg::VehicleState later = state(1, kEpoch + 6.0 * silent, Vec3(1, 5, 2));
  later.heard = {VehicleId(2)};
  feed(later, kEpoch + 6.0 * silent);
  EXPECT_FALSE(rec->heardOnlyByVehicles(kEpoch + 6.0 * silent));
}

TEST_F(Fixture, ClearanceAgainstGroundTruthOfEveryObstacleKind) {
  feed(committed(1, kEpoch), kEpoch);
  // Vehicle 1 (distances hand-computed from the scenario comment):
  feed(state(1, 1001.0, Vec3(5, 5, 2)), 1001.0);   // before 100 appears: wall 4
  feed(state(1, 1004.0, Vec3(15, 9, 2)), 1004.0);  // 200 centre y = 7: 1.5; wall 8
  feed(state(1, 1005.0, Vec3(5, 6, 2)), 1005.0);   // 100 just appeared: 0.5; wall 5
  feed(state(1, 1007.0, Vec3(15, 4, 2)), 1007.0);  // 200 vanished at 1006; wall 3
  // Vehicle 2 stays far from both.
  feed(state(2, 1003.0, Vec3(1, 9.5, 2)), 1003.0);
  feed(state(2, 1005.5, Vec3(1, 9.5, 2)), 1005.5);
  const RunReport r = rec->report(1010.0);
  EXPECT_NEAR(r.min_obstacle_clearance_m.value(), 0.5, 1e-9);
  EXPECT_NEAR(r.min_static_obstacle_clearance_m.value(), 0.5, 1e-9);
  EXPECT_NEAR(r.min_dynamic_obstacle_clearance_m.value(), 1.5, 1e-9);
  EXPECT_NEAR(r.obstacle_clearance_m.at(100).value(), 0.5, 1e-9);
  EXPECT_NEAR(r.obstacle_clearance_m.at(200).value(), 1.5, 1e-9);
  EXPECT_DOUBLE_EQ(r.launch_epoch_s.value(), kEpoch);
  EXPECT_NEAR(r.safety_distance_m, std::sqrt(3.0) * 0.15 + 0.5 + 0.1, 1e-9);
  EXPECT_EQ(r.collisions, 0);
}

TEST_F(Fixture, AStaticObstacleAppliedLaterCountsOnlyFromItsAppearance) {
  feed(committed(1, kEpoch), kEpoch);
  // Vehicle 1 passes where obstacle 100 falls (wall 1005) before it falls.
  feed(state(1, 1001.0, Vec3(5, 5, 2)), 1001.0);
  msg::Obstacle debris;
  debris.id = 100;
  debris.position_m = Vec3(5, 5, 2);
  debris.size_m = Vec3(0.5, 0.0, 0.0);
  debris.observed_wall_s = 1005.0;
  agent::Inbox in;
  in.obstacles = {debris};
  rec->ingest(in, 1005.0);
  feed(state(1, 1006.0, Vec3(8, 5, 2)), 1006.0);  // 100: 2.5; wall 4
  const RunReport r = rec->report(1010.0);
  EXPECT_NEAR(r.min_static_obstacle_clearance_m.value(), 2.5, 1e-9);
  EXPECT_NEAR(r.obstacle_clearance_m.at(100).value(), 2.5, 1e-9);
  EXPECT_EQ(r.obstacle_contact_samples, 0u);
  EXPECT_EQ(r.collisions, 0);
}

TEST_F(Fixture, WithoutALaunchOnlyScenarioObstaclesCount) {
  feed(state(1, 1005.0, Vec3(5, 6, 2)), 1005.0);  // where 100 would be 0.5 away
  const RunReport r = rec->report(1010.0);
  EXPECT_NEAR(r.min_obstacle_clearance_m.value(), 5.0, 1e-9);
  EXPECT_FALSE(r.min_dynamic_obstacle_clearance_m.has_value());
  EXPECT_FALSE(r.obstacle_clearance_m.at(100).has_value());
  EXPECT_FALSE(r.launch_epoch_s.has_value());
}

TEST_F(Fixture, AStateInsideTheMovingObstacleIsACollision) {
  feed(committed(1, kEpoch), kEpoch);
  // At wall 1003 the dynamic sphere's centre is at (15,5,2).
  feed(state(1, 1003.0, Vec3(15, 5.1, 2)), 1003.0);
  const RunReport r = rec->report(1010.0);
  EXPECT_NEAR(r.min_dynamic_obstacle_clearance_m.value(), -0.4, 1e-9);
  EXPECT_EQ(r.obstacle_contact_samples, 1u);
  EXPECT_EQ(r.collisions, 1);
}

TEST_F(Fixture, FlownAccelerationAndSpeedInSimulatedUnits) {
  // Wall velocities at time scale 2: (2,0,0) is 1 m/s simulated.
  feed(state(1, 1000.0, Vec3(2, 5, 2), Vec3(2, 0, 0)), 1000.0);
  feed(state(1, 1000.5, Vec3(3, 5, 2), Vec3(2, 0, 0)), 1000.5);  // a = 0
  // Δv_sim = 1 over Δt_sim = 1 s: 1 m/s².
  feed(state(1, 1001.0, Vec3(4, 5, 2), Vec3(2, 2, 0)), 1001.0);
  // A splice: Δv_sim = 1 over Δt_sim = 0.2 s: 5 m/s².
  feed(state(1, 1001.1, Vec3(4, 5.2, 2), Vec3(0, 2, 0)), 1001.1);
  // Holding and arrived states never pair with a flying one.
  feed(state(1, 1001.2, Vec3(4, 5.3, 2), Vec3(40, 0, 0), msg::Phase::kHolding), 1001.2);
  feed(state(1, 1001.3, Vec3(4, 5.3, 2), Vec3(0, 0, 0), msg::Phase::kFlying), 1001.3);
  feed(state(1, 1001.4, Vec3(4, 5.3, 2), Vec3(0, 0, 0), msg::Phase::kArrived), 1001.4);
  const VehicleReport v = rec->report(1002.0).per_vehicle.at(VehicleId(1));
  EXPECT_NEAR(v.max_flown_acceleration_mps2.value(), 5.0, 1e-9);
  EXPECT_NEAR(v.max_flown_speed_mps.value(), std::sqrt(2.0), 1e-12);
  feed(state(2, 1000.0, Vec3(1, 9, 2), Vec3(2, 0, 0)), 1000.0);
  EXPECT_FALSE(rec->report(1002.0).per_vehicle.at(VehicleId(2)).max_flown_acceleration_mps2)
      << "one state gives no acceleration";
}

TEST_F(Fixture, DroppedMessagesCountedByKindReasonAndSender) {
  msg::Trajectory bad = committed(1, kEpoch);
  bad.control_points[1].x() = std::nan("");
  const std::string bad_reason = msg::validateTrajectory(bad, kEpoch);
  ASSERT_FALSE(bad_reason.empty());
  msg::Trajectory stranger = committed(1, kEpoch);
  stranger.vehicle = VehicleId(9);
  msg::Obstacle flat;
  flat.id = 55;
  flat.size_m = Vec3(0, 0, 0);
  msg::Obstacle good;
  good.id = 56;
  good.size_m = Vec3(1, 0, 0);

  agent::Inbox in;
  in.trajectories = {bad, stranger};
  in.states = {state(9, 1000.0, Vec3(1, 5, 2)), state(9, 1000.1, Vec3(1, 5, 2)),
               state(2, 1000.0, Vec3(std::nan(""), 5, 2))};
  in.obstacles = {flat, good};
  rec->ingest(in, kEpoch);
  feed(state(9, 1002.0, Vec3(1, 5, 2)), kEpoch + 2.0);  // after the log period

  const RunReport r = rec->report(kEpoch + 3.0);
  const DroppedMessages& d = r.dropped_messages;
  EXPECT_EQ(d.total, 7u);
  EXPECT_EQ(d.by_kind.at("trajectory"), 2u);
  EXPECT_EQ(d.by_kind.at("state"), 4u);
  EXPECT_EQ(d.by_kind.at("obstacle"), 1u);
  EXPECT_EQ(d.by_reason.at("not a scenario vehicle"), 4u);
  EXPECT_EQ(d.by_reason.at(bad_reason), 1u);
  EXPECT_EQ(d.by_reason.at(msg::validateObstacle(flat)), 1u);
  EXPECT_EQ(d.by_sender.at("vehicle 9"), 4u);
  EXPECT_EQ(d.by_sender.at("vehicle 1"), 1u);
  EXPECT_EQ(d.by_sender.at("vehicle 2"), 1u);
  EXPECT_EQ(d.by_sender.at("obstacle 55"), 1u);
  EXPECT_EQ(r.unknown_vehicle_messages, 4u);
  EXPECT_EQ(r.rejected_messages, 3u);
  EXPECT_EQ(r.per_vehicle.count(VehicleId(9)), 0u) << "an unknown vehicle is not refereed";
  EXPECT_EQ(r.trajectory_messages, 0u);
  EXPECT_FALSE(r.launch_epoch_s.has_value()) << "dropped trajectories never set the epoch";

  // Vehicle 9's second and third drops fell within the log period: one line, then a line
  // that says two were not logged.
  const auto events = lines("event");
  ASSERT_EQ(events.size(), 5u);
  int from9 = 0;
  for (const auto& e : events) {
    EXPECT_EQ(e["what"], "dropped_message");
    from9 += e["sender"] == "vehicle 9";
  }
  EXPECT_EQ(from9, 2);
  EXPECT_EQ(events.back()["sender"], "vehicle 9");
  EXPECT_EQ(events.back()["suppressed"], 2);
  ASSERT_EQ(logs.size(), 5u);
  EXPECT_NE(logs.back().find("dropped state from vehicle 9: not a scenario vehicle (2 more"),
            std::string::npos)
      << logs.back();
  const auto obstacles = lines("obstacle");
  ASSERT_EQ(obstacles.size(), 1u);
  EXPECT_EQ(obstacles[0]["id"], 56);
}

TEST_F(Fixture, ClockOffsetRelativeToTheMedianVehicle) {
  // Receive time − send time per vehicle: 1 at 10 ms (one 2 s outlier), 2 at 30 ms, 3 at
  // 530 ms (its clock lags by 0.5 s), 4 too few states for an estimate.
  auto send = [&](std::uint32_t id, int n, double delay_s, double t0) {
    for (int i = 0; i < n; ++i) {
      const double t = t0 + 0.1 * i;
      feed(state(id, t, Vec3(2, 2 + 2 * id, 2), Vec3::Zero(), msg::Phase::kNegotiating),
           t + delay_s);
    }
  };
  send(1, 5, 0.010, 1000.0);
  feed(state(1, 1001.0, Vec3(2, 4, 2), Vec3::Zero(), msg::Phase::kNegotiating), 1003.0);
  send(2, 5, 0.030, 1000.0);
  send(3, 5, 0.530, 1000.0);
  send(4, 4, 0.010, 1000.0);
  const RunReport r = rec->finish(1010.0);
  // Medians 0.010, 0.030, 0.530: the reference is their median, 0.030.
  EXPECT_NEAR(r.per_vehicle.at(VehicleId(1)).clock_offset_s.value(), -0.020, 1e-9);
  EXPECT_NEAR(r.per_vehicle.at(VehicleId(2)).clock_offset_s.value(), 0.0, 1e-9);
  EXPECT_NEAR(r.per_vehicle.at(VehicleId(3)).clock_offset_s.value(), 0.500, 1e-9);
  EXPECT_FALSE(r.per_vehicle.at(VehicleId(4)).clock_offset_s.has_value());
  EXPECT_EQ(r.clock_offset_suspects, std::vector<VehicleId>{VehicleId(3)});
  EXPECT_DOUBLE_EQ(r.clock_offset_tolerance_s, 0.25);
  const auto events = lines("event");
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0]["what"], "clock_offset_suspect");
  EXPECT_EQ(events[0]["vehicle"], 3);
  EXPECT_NEAR(events[0]["clock_offset_s"].get<double>(), 0.50, 1e-9);
  EXPECT_EQ(lines("summary").size(), 1u);
}

TEST_F(Fixture, ATighterToleranceFlagsMore) {
  options.clock_offset_tolerance_s = 0.01;
  start();
  for (int i = 0; i < 5; ++i) {
    feed(state(1, 1000.0 + i, Vec3(2, 4, 2)), 1000.0 + i + 0.01);
    feed(state(2, 1000.0 + i, Vec3(2, 6, 2)), 1000.0 + i + 0.03);
    feed(state(3, 1000.0 + i, Vec3(2, 8, 2)), 1000.0 + i + 0.01);
  }
  EXPECT_EQ(rec->report(1010.0).clock_offset_suspects, std::vector<VehicleId>{VehicleId(2)});
}

TEST_F(Fixture, BadOptionsAreNamed) {
  options.clock_offset_tolerance_s = -1.0;
  try {
    start();
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("clock_offset_tolerance_s"), std::string::npos);
  }
}

TEST_F(Fixture, RunReportJsonKeepsTheFormatAndReadsBackExactly) {
  feed(committed(1, kEpoch), kEpoch);
  msg::Trajectory later = committed(1, kEpoch);
  later.revision = 2;
  later.knots = {0.5, 0.5, 0.5, 0.5, 2, 2, 2, 2};
  feed(later, kEpoch + 0.2);
  msg::Trajectory failed = committed(2, kEpoch);
  failed.status = msg::TrajectoryStatus::kFailed;
  feed(failed, kEpoch);
  feed(state(1, 1001.0, Vec3(2, 5, 2), Vec3(2, 0, 0)), 1001.0);
  feed(state(1, 1003.0, Vec3(4, 5, 2), Vec3(0, 0, 0), msg::Phase::kArrived), 1003.0);
  feed(state(3, 1002.0, Vec3(2, 11, 2)), 1002.0);
  rec->finish(1010.0);
  const auto summaries = lines("summary");
  ASSERT_EQ(summaries.size(), 1u);
  const nlohmann::json& written = summaries[0]["report"];
  // The documented keys (docs/recording-format.md), no more, no fewer.
  std::set<std::string> keys;
  for (const auto& [k, v] : written.items()) keys.insert(k);
  EXPECT_EQ(keys, (std::set<std::string>{"scenario",
                                         "vehicles",
                                         "arrived",
                                         "failed",
                                         "collisions",
                                         "vehicle_contacts",
                                         "obstacle_contact_samples",
                                         "separation_violations",
                                         "min_separation_m",
                                         "min_separation_at",
                                         "required_separation_m",
                                         "min_obstacle_clearance_m",
                                         "min_static_obstacle_clearance_m",
                                         "min_dynamic_obstacle_clearance_m",
                                         "obstacle_clearance_m",
                                         "launch_epoch_s",
                                         "safety_distance_m",
                                         "roadmap_digests_equal",
                                         "roadmap_digests",
                                         "agreement_time_s",
                                         "makespan_s",
                                         "makespan_wall_s",
                                         "trajectory_messages",
                                         "trajectory_bytes_mean",
                                         "dense_equivalent_bytes_mean",
                                         "state_messages",
                                         "rejected_messages",
                                         "rejected_senders",
                                         "undecodable_messages",
                                         "unknown_vehicle_messages",
                                         "unknown_vehicle_senders",
                                         "duplicate_writer_messages",
                                         "duplicate_writers",
                                         "partition_mismatch_messages",
                                         "dropped_messages",
                                         "clock_offset_suspects",
                                         "clock_offset_tolerance_s",
                                         "monitor_wall_s",
                                         "per_vehicle"}));
  const nlohmann::json& v1 = written["per_vehicle"]["1"];
  EXPECT_EQ(v1["phase"], "arrived");
  EXPECT_DOUBLE_EQ(v1["stretch_factor"].get<double>(), 1.5);
  EXPECT_DOUBLE_EQ(v1["delay_s"].get<double>(), 0.5);
  EXPECT_EQ(v1["rescaled"], true);
  EXPECT_DOUBLE_EQ(v1["arrival_time_s"].get<double>(), 6.0);  // (1003 - 1000) wall s × 2
  EXPECT_FALSE(written["per_vehicle"]["2"].contains("stretch_factor")) << "its trajectory failed";
  EXPECT_FALSE(written["per_vehicle"]["3"].contains("arrival_time_s")) << "it never arrived";
  EXPECT_EQ(written["failed"], nlohmann::json::array({2}));
  EXPECT_EQ(written["min_separation_at"]["vehicles"].size(), 2u);
  EXPECT_FALSE(written.contains("timed_out")) << "swarm_monitor adds it to report.json only";

  const RunReport back = written.get<RunReport>();
  EXPECT_EQ(nlohmann::json(back), written);
  EXPECT_EQ(back.per_vehicle.at(VehicleId(1)).timing.value().knots_final, later.knots);
  EXPECT_FALSE(back.per_vehicle.at(VehicleId(2)).timing.has_value());
  RunReport with_timeout = back;
  with_timeout.timed_out = false;
  EXPECT_EQ(nlohmann::json(with_timeout).get<RunReport>().timed_out, std::optional<bool>(false));
}

/// The message of the RunReportError that reading `j` throws ("" when none is thrown).
std::string readError(const nlohmann::json& j) {
  try {
    j.get<RunReport>();
  } catch (const RunReportError& e) {
    return e.what();
  }
  return "";
}

TEST_F(Fixture, RunReportReadingNamesTheMissingOrIllTypedKey) {
  feed(committed(1, kEpoch), kEpoch);
  feed(state(1, 1001.0, Vec3(2, 5, 2)), 1001.0);
  const nlohmann::json good = rec->report(1010.0);
  EXPECT_EQ(readError(good), "");
  nlohmann::json j = good;
  j.erase("arrived");
  EXPECT_NE(readError(j).find("missing key 'arrived'"), std::string::npos) << readError(j);
  j = good;
  j["collisions"] = "none";
  EXPECT_NE(readError(j).find("key 'collisions' must be an integer"), std::string::npos)
      << readError(j);
  j = good;
  j["per_vehicle"]["1"].erase("phase");
  EXPECT_NE(readError(j).find("missing key 'per_vehicle.1.phase'"), std::string::npos)
      << readError(j);
  j = good;
  j["per_vehicle"]["1"].erase("roadmap_digest");  // one of the timing group alone
  EXPECT_NE(readError(j).find("missing key 'per_vehicle.1.roadmap_digest'"), std::string::npos)
      << readError(j);
  j = good;
  j["min_separation_m"] = true;
  EXPECT_NE(readError(j).find("'min_separation_m' must be a number or null"), std::string::npos)
      << readError(j);
  j = good;
  j["dropped_messages"]["by_kind"]["state"] = -1;
  EXPECT_NE(readError(j).find("'dropped_messages.by_kind.state' must be a non-negative"),
            std::string::npos)
      << readError(j);
  EXPECT_NE(readError(nlohmann::json::array()).find("not an object"), std::string::npos);
}

}  // namespace
}  // namespace swarm::monitor
