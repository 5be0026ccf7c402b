#include "swarm/dds/convert.h"

#include <stdexcept>

namespace swarm::dds {
namespace {

swarm_idl::Point toPoint(const Vec3& v) {
  swarm_idl::Point p;
  p.x(v.x());
  p.y(v.y());
  p.z(v.z());
  return p;
}

Vec3 toVec3(const swarm_idl::Point& p) { return Vec3(p.x(), p.y(), p.z()); }

template <typename T>
Decoded<T> reject(std::string why) {
  Decoded<T> d;
  d.error = std::move(why);
  return d;
}

template <typename T>
Decoded<T> accept(T value) {
  Decoded<T> d;
  d.value = std::move(value);
  return d;
}

}  // namespace

swarm_idl::Trajectory toWire(const msg::Trajectory& t) {
  if (t.control_points.size() > swarm_idl::kMaxControlPoints) {
    throw std::invalid_argument("trajectory of vehicle " + std::to_string(t.vehicle.value()) +
                                " has " + std::to_string(t.control_points.size()) +
                                " control points; the wire allows " +
                                std::to_string(swarm_idl::kMaxControlPoints));
  }
  if (t.knots.size() > swarm_idl::kMaxKnots) {
    throw std::invalid_argument("trajectory of vehicle " + std::to_string(t.vehicle.value()) +
                                " has " + std::to_string(t.knots.size()) +
                                " knots; the wire allows " + std::to_string(swarm_idl::kMaxKnots));
  }
  if (t.roadmap_digest.size() > kMaxDigestChars) {
    throw std::invalid_argument("roadmap digest of vehicle " + std::to_string(t.vehicle.value()) +
                                " is longer than " + std::to_string(kMaxDigestChars) + " chars");
  }
  swarm_idl::Trajectory w;
  w.vehicle_id(t.vehicle.value());
  w.format_version(kWireFormatVersion);
  w.revision(t.revision);
  w.launch_wall_s(t.launch_wall_s);
  w.path_length_m(t.path_length_m);
  w.roadmap_digest(t.roadmap_digest);
  w.degree(t.degree);
  std::vector<swarm_idl::Point> points;
  points.reserve(t.control_points.size());
  for (const Vec3& p : t.control_points) {
    points.push_back(toPoint(p));
  }
  w.control_points(std::move(points));
  w.knots(t.knots);
  w.start_wall_s(t.start_wall_s);
  w.time_scale(t.time_scale);
  w.status(static_cast<std::uint8_t>(t.status));
  return w;
}

swarm_idl::VehicleState toWire(const msg::VehicleState& s) {
  swarm_idl::VehicleState w;
  w.vehicle_id(s.vehicle.value());
  w.format_version(kWireFormatVersion);
  w.sent_wall_s(s.sent_wall_s);
  w.flight_sim_s(s.flight_sim_s);
  w.position_m(toPoint(s.position_m));
  w.velocity_mps(toPoint(s.velocity_mps_wall));
  w.phase(static_cast<std::uint8_t>(s.phase));
  w.revision(s.revision);
  std::vector<std::uint32_t> heard;
  heard.reserve(s.heard.size());
  for (VehicleId v : s.heard) heard.push_back(v.value());
  w.heard_vehicles(std::move(heard));
  return w;
}

swarm_idl::Obstacle toWire(const msg::Obstacle& o) {
  swarm_idl::Obstacle w;
  w.obstacle_id(o.id);
  w.format_version(kWireFormatVersion);
  w.kind(static_cast<std::uint8_t>(o.kind));
  w.shape(static_cast<std::uint8_t>(o.shape));
  w.position_m(toPoint(o.position_m));
  w.size_m(toPoint(o.size_m));
  w.velocity_mps(toPoint(o.velocity_mps));
  w.observed_wall_s(o.observed_wall_s);
  w.lifetime_wall_s(o.lifetime_wall_s);
  w.withdrawn(o.withdrawn);
  return w;
}

Decoded<msg::Trajectory> fromWire(const swarm_idl::Trajectory& w) {
  using R = msg::Trajectory;
  if (w.format_version() == 0) {
    return reject<R>("format_version 0");
  }
  if (w.status() > static_cast<std::uint8_t>(msg::TrajectoryStatus::kHolding)) {
    return reject<R>("status " + std::to_string(w.status()) + " out of range");
  }
  if (w.control_points().size() > swarm_idl::kMaxControlPoints) {
    return reject<R>(std::to_string(w.control_points().size()) + " control points exceed " +
                     std::to_string(swarm_idl::kMaxControlPoints));
  }
  if (w.knots().size() > swarm_idl::kMaxKnots) {
    return reject<R>(std::to_string(w.knots().size()) + " knots exceed " +
                     std::to_string(swarm_idl::kMaxKnots));
  }
  if (w.roadmap_digest().size() > kMaxDigestChars) {
    return reject<R>("roadmap digest longer than " + std::to_string(kMaxDigestChars));
  }
  R t;
  t.vehicle = VehicleId(w.vehicle_id());
  t.revision = w.revision();
  t.launch_wall_s = w.launch_wall_s();
  t.path_length_m = w.path_length_m();
  t.roadmap_digest = w.roadmap_digest();
  t.degree = w.degree();
  t.control_points.reserve(w.control_points().size());
  for (const auto& p : w.control_points()) {
    t.control_points.push_back(toVec3(p));
  }
  t.knots = w.knots();
  t.start_wall_s = w.start_wall_s();
  t.time_scale = w.time_scale();
  t.status = static_cast<msg::TrajectoryStatus>(w.status());
  return accept(std::move(t));
}

Decoded<msg::VehicleState> fromWire(const swarm_idl::VehicleState& w) {
  using R = msg::VehicleState;
  if (w.format_version() == 0) {
    return reject<R>("format_version 0");
  }
  if (w.phase() > static_cast<std::uint8_t>(msg::Phase::kFailed)) {
    return reject<R>("phase " + std::to_string(w.phase()) + " out of range");
  }
  R s;
  s.vehicle = VehicleId(w.vehicle_id());
  s.sent_wall_s = w.sent_wall_s();
  s.flight_sim_s = w.flight_sim_s();
  s.position_m = toVec3(w.position_m());
  s.velocity_mps_wall = toVec3(w.velocity_mps());
  s.phase = static_cast<msg::Phase>(w.phase());
  s.revision = w.revision();
  s.heard.reserve(w.heard_vehicles().size());
  for (std::uint32_t v : w.heard_vehicles()) s.heard.push_back(VehicleId(v));
  return accept(std::move(s));
}

Decoded<msg::Obstacle> fromWire(const swarm_idl::Obstacle& w) {
  using R = msg::Obstacle;
  if (w.format_version() == 0) {
    return reject<R>("format_version 0");
  }
  if (w.kind() > static_cast<std::uint8_t>(msg::ObstacleKind::kDynamic)) {
    return reject<R>("kind " + std::to_string(w.kind()) + " out of range");
  }
  if (w.shape() > static_cast<std::uint8_t>(msg::ObstacleShape::kCylinder)) {
    return reject<R>("shape " + std::to_string(w.shape()) + " out of range");
  }
  R o;
  o.id = w.obstacle_id();
  o.kind = static_cast<msg::ObstacleKind>(w.kind());
  o.shape = static_cast<msg::ObstacleShape>(w.shape());
  o.position_m = toVec3(w.position_m());
  o.size_m = toVec3(w.size_m());
  o.velocity_mps = toVec3(w.velocity_mps());
  o.observed_wall_s = w.observed_wall_s();
  o.lifetime_wall_s = w.lifetime_wall_s();
  o.withdrawn = w.withdrawn();
  return accept(std::move(o));
}

}  // namespace swarm::dds
