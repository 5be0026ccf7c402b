#include <gtest/gtest.h>

#include "swarm/env/obstacle_model.h"

namespace swarm::env {
namespace {

msg::Obstacle movingBox() {
  msg::Obstacle o;
  o.kind = msg::ObstacleKind::kDynamic;
  o.shape = msg::ObstacleShape::kBox;
  o.position_m = Vec3(1, 2, 3);
  o.size_m = Vec3(0.5, 1.0, 2.0);
  o.velocity_mps = Vec3(1, 0, 0);
  o.observed_wall_s = 100.0;
  return o;
}

TEST(ObstacleModel, DynamicObstacleMovesWithSimulatedTime) {
  const msg::Obstacle o = movingBox();
  // 2 wall seconds at time scale 5 are 10 simulated seconds at 1 m/s.
  EXPECT_TRUE(predictedPosition(o, 102.0, 5.0).isApprox(Vec3(11, 2, 3)));
  msg::Obstacle s = o;
  s.kind = msg::ObstacleKind::kStatic;
  EXPECT_TRUE(predictedPosition(s, 102.0, 5.0).isApprox(Vec3(1, 2, 3)));
}

TEST(ObstacleModel, DistanceIsToThePredictedSurface) {
  const msg::Obstacle o = movingBox();
  // At t = 101 (scale 1) the box spans x 1.5..2.5; a point at x = 4 is 1.5 m away.
  EXPECT_NEAR(distanceAt(o, Vec3(4, 2, 3), 101.0, 1.0), 1.5, 1e-12);
  EXPECT_LT(distanceAt(o, Vec3(2, 2, 3), 101.0, 1.0), 0.0);
}

TEST(ObstacleModel, BoundingSphereEnclosesEveryShape) {
  for (msg::ObstacleShape shape :
       {msg::ObstacleShape::kSphere, msg::ObstacleShape::kBox, msg::ObstacleShape::kCylinder}) {
    msg::Obstacle o = movingBox();
    o.shape = shape;
    const Vec3 c = boundingCentre(o, o.position_m);
    const double r = boundingRadius(o);
    for (const Vec3& p : surfacePoints(shapeAt(o, o.position_m), 0.1)) {
      EXPECT_LE((p - c).norm(), r + 1e-9) << static_cast<int>(shape);
    }
  }
}

}  // namespace
}  // namespace swarm::env
