#include "swarm/env/obstacle_script.h"

#include <gtest/gtest.h>

#include "swarm/env/obstacle_model.h"

namespace swarm::env {
namespace {

constexpr double kEpoch = 1000.0;

/// A sphere of radius 0.5 at (1,2,3) that appears 10 simulated seconds after launch, moves at
/// (1,0,0) m per simulated second and vanishes at 30 simulated seconds.
config::ScriptedObstacle movingSphere() {
  config::ScriptedObstacle o;
  o.id = 7;
  o.shape = Sphere{Vec3(1, 2, 3), 0.5};
  o.dynamic = true;
  o.velocity_mps = Vec3(1, 0, 0);
  o.appear_at_sim_s = 10.0;
  o.vanish_at_sim_s = 30.0;
  return o;
}

msg::Trajectory trajectory(std::uint32_t vehicle, double launch_s, msg::TrajectoryStatus s) {
  msg::Trajectory t;
  t.vehicle = VehicleId(vehicle);
  t.launch_wall_s = launch_s;
  t.status = s;
  return t;
}

TEST(LaunchEpoch, EarliestCommittedLaunchOfSeveralTrajectories) {
  LaunchEpoch e;
  EXPECT_FALSE(e.wallTime_s());
  EXPECT_FALSE(e.observe(trajectory(1, 90.0, msg::TrajectoryStatus::kNegotiating)));
  EXPECT_FALSE(e.observe(trajectory(2, 80.0, msg::TrajectoryStatus::kHolding)));
  EXPECT_FALSE(e.observe(trajectory(3, 70.0, msg::TrajectoryStatus::kFailed)));
  EXPECT_FALSE(e.wallTime_s()) << "only committed trajectories mark the launch";
  EXPECT_TRUE(e.observe(trajectory(1, 105.0, msg::TrajectoryStatus::kCommitted)));
  EXPECT_DOUBLE_EQ(*e.wallTime_s(), 105.0);
  EXPECT_FALSE(e.observe(trajectory(2, 110.0, msg::TrajectoryStatus::kCommitted)));
  EXPECT_DOUBLE_EQ(*e.wallTime_s(), 105.0) << "a later launch group does not move the epoch";
  EXPECT_TRUE(e.observe(trajectory(3, 100.0, msg::TrajectoryStatus::kCommitted)));
  EXPECT_DOUBLE_EQ(*e.wallTime_s(), 100.0) << "a late message of an earlier group corrects it";
  EXPECT_FALSE(e.observe(trajectory(3, 100.0, msg::TrajectoryStatus::kCommitted)));
}

TEST(ObstacleScript, WallTimesFollowTheTimeScale) {
  const config::ScriptedObstacle o = movingSphere();
  // Time scale 5: 10 simulated seconds are 2 wall seconds, 30 are 6.
  EXPECT_DOUBLE_EQ(appearWallTime_s(o, kEpoch, 5.0), 1002.0);
  EXPECT_DOUBLE_EQ(*vanishWallTime_s(o, kEpoch, 5.0), 1006.0);
  config::ScriptedObstacle forever = o;
  forever.vanish_at_sim_s = 0.0;
  EXPECT_FALSE(vanishWallTime_s(forever, kEpoch, 5.0));
}

TEST(ObstacleScript, NothingBeforeItAppears) {
  const config::ScriptedObstacle o = movingSphere();
  EXPECT_FALSE(observe(o, kEpoch, 1009.999, 1.0));
  EXPECT_FALSE(scriptedShapeAt(o, kEpoch, 1009.999, 1.0));
  EXPECT_TRUE(observe(o, kEpoch, 1010.0, 1.0)) << "it exists from its appearance on";
}

TEST(ObstacleScript, MovingSphereAtTimeScaleOne) {
  const config::ScriptedObstacle o = movingSphere();
  // 4 wall seconds after appearing at scale 1: 4 m along x.
  const auto m = observe(o, kEpoch, 1014.0, 1.0);
  ASSERT_TRUE(m);
  EXPECT_EQ(m->id, 7u);
  EXPECT_EQ(m->kind, msg::ObstacleKind::kDynamic);
  EXPECT_EQ(m->shape, msg::ObstacleShape::kSphere);
  EXPECT_TRUE(m->position_m.isApprox(Vec3(5, 2, 3)));
  EXPECT_TRUE(m->size_m.isApprox(Vec3(0.5, 0, 0)));
  EXPECT_TRUE(m->velocity_mps.isApprox(Vec3(1, 0, 0)));
  EXPECT_DOUBLE_EQ(m->observed_wall_s, 1014.0);
  EXPECT_DOUBLE_EQ(m->lifetime_wall_s, 16.0);  // vanishes at wall 1030
  EXPECT_FALSE(m->withdrawn);
  const auto truth = scriptedShapeAt(o, kEpoch, 1014.0, 1.0);
  ASSERT_TRUE(truth);
  EXPECT_NEAR(signedDistance(*truth, Vec3(7, 2, 3)), 1.5, 1e-12);
}

TEST(ObstacleScript, MovingSphereAtTimeScaleFive) {
  const config::ScriptedObstacle o = movingSphere();
  // Appears at wall 1002; 1.5 wall seconds later 7.5 simulated seconds have passed: 7.5 m.
  const auto m = observe(o, kEpoch, 1003.5, 5.0);
  ASSERT_TRUE(m);
  EXPECT_NEAR(m->position_m.x(), 8.5, 1e-12);
  EXPECT_DOUBLE_EQ(m->lifetime_wall_s, 2.5);  // vanishes at wall 1006
  // The message's own linear prediction reproduces the truth later on.
  const auto truth = scriptedShapeAt(o, kEpoch, 1005.0, 5.0);
  ASSERT_TRUE(truth);
  EXPECT_NEAR(std::get<Sphere>(*truth).center_m.x(), 16.0, 1e-12);
  EXPECT_TRUE(predictedPosition(*m, 1005.0, 5.0).isApprox(std::get<Sphere>(*truth).center_m));
}

TEST(ObstacleScript, WithdrawnWhereItVanished) {
  const config::ScriptedObstacle o = movingSphere();
  EXPECT_FALSE(observe(o, kEpoch, 1029.999, 1.0)->withdrawn);
  const auto m = observe(o, kEpoch, 1040.0, 1.0);
  ASSERT_TRUE(m);
  EXPECT_TRUE(m->withdrawn);
  // It moved for 20 simulated seconds (10..30) and stopped existing there.
  EXPECT_TRUE(m->position_m.isApprox(Vec3(21, 2, 3)));
  EXPECT_TRUE(m->velocity_mps.isZero());
  EXPECT_DOUBLE_EQ(m->observed_wall_s, 1040.0);
  EXPECT_DOUBLE_EQ(m->lifetime_wall_s, 0.0);
  EXPECT_FALSE(scriptedShapeAt(o, kEpoch, 1030.0, 1.0)) << "gone from its vanishing on";
}

TEST(ObstacleScript, StaticBoxAppearsAndNeverMoves) {
  config::ScriptedObstacle o;
  o.id = 100;
  o.shape = Box{Vec3(0, 0, 0), Vec3(2, 4, 6)};
  o.appear_at_sim_s = 20.0;
  const auto m = observe(o, kEpoch, 1500.0, 2.0);
  ASSERT_TRUE(m);
  EXPECT_EQ(m->kind, msg::ObstacleKind::kStatic);
  EXPECT_EQ(m->shape, msg::ObstacleShape::kBox);
  EXPECT_TRUE(m->position_m.isApprox(Vec3(1, 2, 3)));
  EXPECT_TRUE(m->size_m.isApprox(Vec3(1, 2, 3)));
  EXPECT_TRUE(m->velocity_mps.isZero());
  EXPECT_DOUBLE_EQ(m->lifetime_wall_s, 0.0) << "never vanishes: until withdrawn";
  EXPECT_FALSE(observe(o, kEpoch, 1009.9, 2.0)) << "appears at wall 1010 at time scale 2";
}

TEST(ObstacleScript, CylinderMessageIsBaseCentreRadiusAndHeight) {
  config::ScriptedObstacle o;
  o.id = 3;
  o.shape = Cylinder{Vec3(4, 5, 0), 0.75, 3.0};
  o.dynamic = true;
  o.velocity_mps = Vec3(0, -2, 0);
  const auto m = observe(o, kEpoch, 1001.0, 1.0);
  ASSERT_TRUE(m);
  EXPECT_EQ(m->shape, msg::ObstacleShape::kCylinder);
  EXPECT_TRUE(m->position_m.isApprox(Vec3(4, 3, 0)));
  EXPECT_TRUE(m->size_m.isApprox(Vec3(0.75, 0, 3.0)));
  // The message's solid is the ground truth's solid.
  const auto truth = scriptedShapeAt(o, kEpoch, 1001.0, 1.0);
  ASSERT_TRUE(truth);
  for (const Vec3& p : {Vec3(4, 3, 1), Vec3(6, 3, 1), Vec3(4, 3, 5)}) {
    EXPECT_NEAR(signedDistance(shapeAt(*m, m->position_m), p), signedDistance(*truth, p), 1e-12);
  }
}

TEST(ObstacleScript, PointCloudCannotBeObserved) {
  config::ScriptedObstacle o;
  o.shape = PointCloud{{Vec3(0, 0, 0)}};
  EXPECT_THROW(observe(o, kEpoch, 1001.0, 1.0), std::invalid_argument);
}

}  // namespace
}  // namespace swarm::env
