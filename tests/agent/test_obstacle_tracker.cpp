/// ObstacleTracker: newest dynamic observation wins, static obstacles are applied once and
/// change the digest, bad messages are dropped and named, predictions end at the world's edge.

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "swarm/agent/obstacle_tracker.h"

namespace swarm::agent {
namespace {

const char* kScenario = R"(
name: tracker
bounds: {min: [0, 0, 0], max: [20, 10, 5]}
obstacles: []
vehicle_limits: {size_m: 0.3, v_max_mps: 1.0, a_max_mps2: 1.0, reaction_time_s: 0.1}
roadmap: {seed: 1, samples: 300, k_neighbours: 10, max_edge_length_m: 4.0}
separation_m: 1.0
vehicles:
  - {id: 1, start: [2, 5, 2], goal: [18, 5, 2]}
)";

msg::Obstacle sphere(std::uint32_t id, msg::ObstacleKind kind, double t_s) {
  msg::Obstacle o;
  o.id = id;
  o.kind = kind;
  o.position_m = Vec3(10, 5, 2);
  o.size_m = Vec3(0.5, 0, 0);
  o.velocity_mps = Vec3(1, 0, 0);
  o.observed_wall_s = t_s;
  return o;
}

struct Fixture : ::testing::Test {
  config::Scenario scenario = config::parseScenario(kScenario, "tracker");
  plan::World world{scenario};
  std::vector<std::string> lines;
  ObstacleTracker tracker{{},
                          [this](const std::string&, const std::string& l) { lines.push_back(l); }};
};

TEST_F(Fixture, NewestDynamicObservationIsPredictedToTheWorldsEdge) {
  EXPECT_TRUE(tracker.ingest({sphere(7, msg::ObstacleKind::kDynamic, 100.0)}, world).changed);
  EXPECT_FALSE(tracker.ingest({sphere(7, msg::ObstacleKind::kDynamic, 99.0)}, world).changed);
  const SimClock clock(2.0);
  const std::vector<conflict::Obstruction> o =
      tracker.obstructions(100.0, clock, world.bounds(), 0.5);
  ASSERT_EQ(o.size(), 1u);
  EXPECT_EQ(o[0].id.value(), kObstacleIdBit | 7u);
  EXPECT_DOUBLE_EQ(o[0].required_m, 1.0);
  EXPECT_DOUBLE_EQ(o[0].start_sim_s, 200.0);
  // 1 m per simulated second from x = 10 until x = 20 + 0.5: 10.5 simulated seconds.
  EXPECT_NEAR(o[0].curve.tEnd(), 10.5, 1e-9);
  EXPECT_TRUE(o[0].curve.eval(o[0].curve.tEnd()).isApprox(Vec3(20.5, 5, 2)));
}

TEST_F(Fixture, StaticObstacleIsAppliedOnceAndChangesTheDigest) {
  const std::string before = world.digest();
  const ObstacleUpdate u = tracker.ingest({sphere(3, msg::ObstacleKind::kStatic, 1.0)}, world);
  ASSERT_EQ(u.digests.size(), 1u);
  EXPECT_NE(u.digests[0], before);
  EXPECT_EQ(u.digests[0], world.digest());
  EXPECT_TRUE(tracker.ingest({sphere(3, msg::ObstacleKind::kStatic, 2.0)}, world).digests.empty());
  EXPECT_EQ(tracker.staticApplied(), 1u);
}

TEST_F(Fixture, MalformedObstacleIsDroppedAndNamed) {
  msg::Obstacle bad = sphere(4, msg::ObstacleKind::kDynamic, 1.0);
  bad.size_m = Vec3(-1, 0, 0);
  EXPECT_FALSE(tracker.ingest({bad}, world).changed);
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_NE(lines[0].find("dropped obstacle 4"), std::string::npos);
}

TEST(ObstacleTrackerOptions, BadValuesAreNamed) {
  ObstacleTrackerOptions o;
  o.prediction_horizon_sim_s = 0.0;
  try {
    o.validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("prediction_horizon_sim_s"), std::string::npos);
  }
}

}  // namespace
}  // namespace swarm::agent
