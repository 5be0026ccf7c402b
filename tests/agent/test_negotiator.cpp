/// Negotiator's re-route regions (issue 12 item 2, issue 15 item 1): what stands still on the base
/// path is kept out of, whoever it is — a vehicle, or a stranger parked on the path — while a
/// moving obstacle is left to timing and its predicted line is never taken for a path.

#include <gtest/gtest.h>

#include <vector>

#include "swarm/agent/membership.h"
#include "swarm/agent/negotiator.h"
#include "swarm/agent/obstacle_tracker.h"

namespace swarm::agent {
namespace {

constexpr double kRequired = 2.0;

/// A straight 20 s flight from a to b (four collinear control points).
spline::BSpline line(const Vec3& a, const Vec3& b, double t0 = 0.0, double t1 = 20.0) {
  return spline::BSpline(3, {a, a + (b - a) / 3.0, a + 2.0 * (b - a) / 3.0, b},
                         {t0, t0, t0, t0, t1, t1, t1, t1});
}

struct Fixture : ::testing::Test {
  const Vec3 start{0, 0, 2};
  const Vec3 goal{20, 0, 2};
  Negotiator negotiator{NegotiatorOptions{}, VehicleId(1)};
  void SetUp() override { negotiator.setBase(line(start, goal), {start, goal}, {0.0, 20.0}); }
  const VehicleId stranger{kObstacleIdBit | kStrangerObstacleIdBit | 99u};
  /// An obstacle at p predicted at velocity v for 10 s, as ObstacleTracker predicts one.
  conflict::Obstruction obstacle(VehicleId id, const Vec3& p, const Vec3& v) const {
    return conflict::makeObstruction(id, spline::BSpline(1, {p, p + 10.0 * v}, {0, 0, 10, 10}), 0.0,
                                     kRequired);
  }
};

TEST_F(Fixture, AStrangerParkedOnThePathIsARegionToGoAround) {
  const std::vector<roadmap::KeepOut> k =
      negotiator.standingRegions({obstacle(stranger, Vec3(10, 0.3, 2), Vec3::Zero())}, start, goal);
  ASSERT_EQ(k.size(), 1u);
  EXPECT_TRUE(k[0].centre_m.isApprox(Vec3(10, 0.3, 2)));
  EXPECT_DOUBLE_EQ(k[0].radius_m, kRequired * NegotiatorOptions{}.keep_out_margin);
}

TEST_F(Fixture, AMovingObstacleIsLeftToTiming) {
  EXPECT_TRUE(negotiator
                  .standingRegions(
                      {obstacle(stranger, Vec3(10, -5, 2), Vec3(0, 1, 0)),
                       obstacle(VehicleId(kObstacleIdBit | 4u), Vec3(12, 0, 2), Vec3(0.5, 0, 0))},
                      start, goal)
                  .empty());
}

TEST_F(Fixture, ParkedOffThePathOrOnTheGoalIsNoRegion) {
  EXPECT_TRUE(negotiator
                  .standingRegions({obstacle(stranger, Vec3(10, 6, 2), Vec3::Zero()),
                                    obstacle(stranger, Vec3(19.5, 0, 2), Vec3::Zero())},
                                   start, goal)
                  .empty());
}

TEST_F(Fixture, AnObstaclesPredictedLineIsNoPathToKeepOutOf) {
  // Head-on along the base path: a vehicle's path is kept out of, an obstacle's prediction not.
  const conflict::Obstruction head_on = obstacle(stranger, Vec3(18, 0, 2), Vec3(-1, 0, 0));
  EXPECT_TRUE(negotiator.pathRegions({head_on}, stranger, start, goal).empty());
  const conflict::Obstruction vehicle =
      conflict::makeObstruction(VehicleId(2), line(Vec3(20, 0, 2), Vec3(0, 0, 2)), 0.0, kRequired);
  EXPECT_FALSE(negotiator.pathRegions({vehicle}, VehicleId(2), start, goal).empty());
}

TEST_F(Fixture, AJitteredStandingPositionIsNotANewRegion) {
  const double r = kRequired * NegotiatorOptions{}.keep_out_margin;
  EXPECT_TRUE(negotiator.keepOutOf({{Vec3(10, 0, 2), r}}));
  EXPECT_FALSE(negotiator.keepOutOf({{Vec3(10.02, 0.01, 2), r}}));
  EXPECT_TRUE(negotiator.keepOutOf({{Vec3(11, 0, 2), r}}));
  EXPECT_TRUE(negotiator.keepOutOf({{Vec3(11, 0, 2), 2.0 * r}}));
  EXPECT_EQ(negotiator.keepOuts().size(), 3u);
}

}  // namespace
}  // namespace swarm::agent
