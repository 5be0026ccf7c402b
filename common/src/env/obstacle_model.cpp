#include "swarm/env/obstacle_model.h"

#include <cmath>

#include "swarm/core/sim_clock.h"

namespace swarm::env {

Vec3 predictedPosition(const msg::Obstacle& o, double t_s, double time_scale) {
  if (o.kind == msg::ObstacleKind::kStatic) return o.position_m;
  return o.position_m + o.velocity_mps * SimClock(time_scale).elapsedSim_s(o.observed_wall_s, t_s);
}

Shape shapeAt(const msg::Obstacle& o, const Vec3& position_m) {
  switch (o.shape) {
    case msg::ObstacleShape::kBox:
      return Box{position_m - o.size_m, position_m + o.size_m};
    case msg::ObstacleShape::kCylinder:
      return Cylinder{position_m, o.size_m.x(), o.size_m.z()};
    case msg::ObstacleShape::kSphere:
      break;
  }
  return Sphere{position_m, o.size_m.x()};
}

double boundingRadius(const msg::Obstacle& o) {
  switch (o.shape) {
    case msg::ObstacleShape::kBox:
      return o.size_m.norm();
    case msg::ObstacleShape::kCylinder:
      return std::hypot(o.size_m.x(), 0.5 * o.size_m.z());
    case msg::ObstacleShape::kSphere:
      break;
  }
  return o.size_m.x();
}

Vec3 boundingCentre(const msg::Obstacle& o, const Vec3& position_m) {
  if (o.shape == msg::ObstacleShape::kCylinder) {
    return position_m + Vec3(0.0, 0.0, 0.5 * o.size_m.z());
  }
  return position_m;
}

double distanceAt(const msg::Obstacle& o, const Vec3& p, double t_s, double time_scale) {
  return signedDistance(shapeAt(o, predictedPosition(o, t_s, time_scale)), p);
}

}  // namespace swarm::env
