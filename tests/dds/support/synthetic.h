#pragma once
/// Deterministic test messages shared by the DDS tests and dds_probe, so a receiving process
/// can check a trajectory equals what the sending process built.

#include <cmath>

#include "swarm/msg/messages.h"

namespace swarm::dds::testing {

/// A cubic B-spline-shaped trajectory whose every field depends on (vehicle, revision).
inline msg::Trajectory syntheticTrajectory(std::uint32_t vehicle, std::uint32_t revision,
                                           int control_points = 12) {
  msg::Trajectory t;
  t.vehicle = VehicleId(vehicle);
  t.revision = revision;
  t.launch_wall_s = 1.7e9 + vehicle;
  t.path_length_m = 10.0 + 0.5 * vehicle;
  t.roadmap_digest = "0123456789abcdef";
  t.degree = 3;
  for (int i = 0; i < control_points; ++i) {
    t.control_points.emplace_back(i + 0.25 * vehicle, std::sin(0.1 * i) * revision, 1.5 + 0.01 * i);
  }
  const int knots = control_points + t.degree + 1;
  for (int i = 0; i < knots; ++i) {
    t.knots.push_back(0.5 * i * (1.0 + 0.1 * revision));
  }
  t.start_wall_s = 1.7e9 + 30.0;
  t.time_scale = 5.0;
  t.status =
      (revision % 2 == 0) ? msg::TrajectoryStatus::kCommitted : msg::TrajectoryStatus::kNegotiating;
  return t;
}

/// Field-by-field equality (exact: the wire carries doubles bit for bit).
inline bool sameTrajectory(const msg::Trajectory& a, const msg::Trajectory& b) {
  return a.vehicle == b.vehicle && a.revision == b.revision && a.launch_wall_s == b.launch_wall_s &&
         a.path_length_m == b.path_length_m && a.roadmap_digest == b.roadmap_digest &&
         a.degree == b.degree && a.control_points == b.control_points && a.knots == b.knots &&
         a.start_wall_s == b.start_wall_s && a.time_scale == b.time_scale && a.status == b.status;
}

}  // namespace swarm::dds::testing
