#include "swarm/env/obstacle_script.h"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "swarm/core/sim_clock.h"

namespace swarm::env {
namespace {

/// The solid moved by d.
Shape translated(const Shape& s, const Vec3& d) {
  struct V {
    const Vec3& d;
    Shape operator()(const Box& b) const { return Box{b.min_m + d, b.max_m + d}; }
    Shape operator()(const Sphere& b) const { return Sphere{b.center_m + d, b.radius_m}; }
    Shape operator()(const Cylinder& c) const {
      return Cylinder{c.base_center_m + d, c.radius_m, c.height_m};
    }
    Shape operator()(const PointCloud& c) const {
      PointCloud out;
      out.points_m.reserve(c.points_m.size());
      for (const Vec3& p : c.points_m) out.points_m.push_back(p + d);
      return out;
    }
  };
  return std::visit(V{d}, s);
}

/// Fills shape, position and size of a message from a solid (the layout of msg::Obstacle).
void describe(const Shape& s, std::uint32_t id, msg::Obstacle& m) {
  if (const auto* b = std::get_if<Box>(&s)) {
    m.shape = msg::ObstacleShape::kBox;
    m.position_m = 0.5 * (b->min_m + b->max_m);
    m.size_m = 0.5 * (b->max_m - b->min_m);
  } else if (const auto* sp = std::get_if<Sphere>(&s)) {
    m.shape = msg::ObstacleShape::kSphere;
    m.position_m = sp->center_m;
    m.size_m = Vec3(sp->radius_m, 0.0, 0.0);
  } else if (const auto* c = std::get_if<Cylinder>(&s)) {
    m.shape = msg::ObstacleShape::kCylinder;
    m.position_m = c->base_center_m;
    m.size_m = Vec3(c->radius_m, 0.0, c->height_m);
  } else {
    throw std::invalid_argument("scripted obstacle " + std::to_string(id) +
                                ": a point cloud cannot be scripted");
  }
}

/// Displacement of the reference point at wall time t (clamped to the obstacle's existence).
Vec3 displacement(const config::ScriptedObstacle& o, double epoch_wall_s, double t_wall_s,
                  double time_scale) {
  if (!o.dynamic) return Vec3::Zero();
  const double appear = appearWallTime_s(o, epoch_wall_s, time_scale);
  double t = std::max(t_wall_s, appear);
  if (const auto vanish = vanishWallTime_s(o, epoch_wall_s, time_scale)) t = std::min(t, *vanish);
  return o.velocity_mps * SimClock(time_scale).elapsedSim_s(appear, t);
}

}  // namespace

bool LaunchEpoch::observe(const msg::Trajectory& t) {
  if (t.status != msg::TrajectoryStatus::kCommitted) return false;
  if (epoch_s_ && *epoch_s_ <= t.launch_wall_s) return false;
  epoch_s_ = t.launch_wall_s;
  return true;
}

double scriptWallTime_s(double script_s, double epoch_wall_s, double time_scale) {
  return epoch_wall_s + SimClock(time_scale).toWall_s(script_s);
}

double appearWallTime_s(const config::ScriptedObstacle& o, double epoch_wall_s, double time_scale) {
  return scriptWallTime_s(o.appear_at_sim_s, epoch_wall_s, time_scale);
}

std::optional<double> vanishWallTime_s(const config::ScriptedObstacle& o, double epoch_wall_s,
                                       double time_scale) {
  if (o.vanish_at_sim_s == 0.0) return std::nullopt;
  return scriptWallTime_s(o.vanish_at_sim_s, epoch_wall_s, time_scale);
}

std::optional<Shape> scriptedShapeAt(const config::ScriptedObstacle& o, double epoch_wall_s,
                                     double t_wall_s, double time_scale) {
  if (t_wall_s < appearWallTime_s(o, epoch_wall_s, time_scale)) return std::nullopt;
  const auto vanish = vanishWallTime_s(o, epoch_wall_s, time_scale);
  if (vanish && t_wall_s >= *vanish) return std::nullopt;
  return translated(o.shape, displacement(o, epoch_wall_s, t_wall_s, time_scale));
}

std::optional<msg::Obstacle> observe(const config::ScriptedObstacle& o, double epoch_wall_s,
                                     double now_wall_s, double time_scale) {
  if (now_wall_s < appearWallTime_s(o, epoch_wall_s, time_scale)) return std::nullopt;
  const auto vanish = vanishWallTime_s(o, epoch_wall_s, time_scale);
  const bool gone = vanish && now_wall_s >= *vanish;
  msg::Obstacle m;
  m.id = o.id;
  m.kind = o.dynamic ? msg::ObstacleKind::kDynamic : msg::ObstacleKind::kStatic;
  describe(translated(o.shape, displacement(o, epoch_wall_s, now_wall_s, time_scale)), o.id, m);
  m.observed_wall_s = now_wall_s;
  m.withdrawn = gone;
  if (!gone) {
    m.velocity_mps = o.dynamic ? o.velocity_mps : Vec3::Zero();
    m.lifetime_wall_s = vanish ? *vanish - now_wall_s : 0.0;
  }
  return m;
}

}  // namespace swarm::env
