#pragma once
/// The one conversion between wall time and simulated time.

namespace swarm {

/// Wall time is UNIX seconds: what hosts agree on (NTP/PTP) and what the wire carries
/// (`*_wall_s`). Simulated time is wall time × time_scale: what trajectory knots, obstacle
/// velocities and the vehicle dynamics are in (`*_sim_s`). Every conversion goes through here.
class SimClock {
 public:
  explicit SimClock(double time_scale = 1.0) : scale_(time_scale) {}

  /// Simulated seconds per wall second.
  double scale() const { return scale_; }
  /// The simulated instant of a wall instant.
  double toSim_s(double wall_s) const { return wall_s * scale_; }
  /// The wall instant of a simulated instant.
  double toWall_s(double sim_s) const { return sim_s / scale_; }
  /// Simulated seconds elapsed between two wall instants.
  double elapsedSim_s(double from_wall_s, double to_wall_s) const {
    return (to_wall_s - from_wall_s) * scale_;
  }

 private:
  double scale_;
};

}  // namespace swarm
