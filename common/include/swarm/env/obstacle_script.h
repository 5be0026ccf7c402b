#pragma once
/// Scripted obstacles (config::ScriptedObstacle) played against the wall clock: what an observer
/// publishes and where the obstacle truly is. Shared by swarm_obstacles (the injector) and the
/// monitor (the referee), so both derive the same epoch and the same positions from the same
/// messages.
///
/// Time base:
/// - The swarm's launch ("epoch") is the earliest `launch_wall_s` (wall, UNIX seconds) among the
///   kCommitted trajectories heard so far (LaunchEpoch). It can only move earlier: a committed
///   trajectory of an earlier launch group that arrives late corrects it.
/// - `appear_at_sim_s` and `vanish_at_sim_s` (YAML `appear_at_s`, `vanish_at_s`) are SIMULATED
/// seconds after the epoch, so at wall time
///   t_appear = epoch + appear_at_sim_s / time_scale the obstacle appears; it is gone from
///   t_vanish = epoch + vanish_at_sim_s / time_scale on (vanish_at_sim_s = 0: never). It exists on
///   [t_appear, t_vanish).
/// - velocity_mps is metres per simulated second: at wall time t in that interval the reference
///   point (sphere/box centre, cylinder base centre) is
///   shape position + v·(t − t_appear)·time_scale. Static obstacles never move.

#include <optional>

#include "swarm/config/scenario.h"
#include "swarm/env/obstacles.h"
#include "swarm/msg/messages.h"

namespace swarm::env {

/// Learns the swarm's epoch from trajectories. Feed it only trajectories that passed
/// msg::validateTrajectory (and come from scenario vehicles): one absurd launch time would move
/// the epoch for everyone who believes it. Not thread-safe.
class LaunchEpoch {
 public:
  /// Takes one trajectory into account; returns true if the epoch changed.
  bool observe(const msg::Trajectory& t);
  /// The epoch (wall, UNIX seconds), or nullopt before any committed trajectory was heard.
  std::optional<double> wallTime_s() const { return epoch_s_; }

 private:
  std::optional<double> epoch_s_;
};

/// Wall time at which simulated second `script_s` after the epoch falls.
double scriptWallTime_s(double script_s, double epoch_wall_s, double time_scale);

/// Wall time the obstacle appears.
double appearWallTime_s(const config::ScriptedObstacle& o, double epoch_wall_s, double time_scale);

/// Wall time the obstacle vanishes, or nullopt if it never does.
std::optional<double> vanishWallTime_s(const config::ScriptedObstacle& o, double epoch_wall_s,
                                       double time_scale);

/// Ground truth for the referee: the obstacle's solid at wall time t_wall_s, or nullopt when it
/// does not exist then (before it appears, from its vanishing on).
std::optional<Shape> scriptedShapeAt(const config::ScriptedObstacle& o, double epoch_wall_s,
                                     double t_wall_s, double time_scale);

/// The message an observer publishes at now_wall_s, nullopt before the obstacle appears.
/// While it exists: kind from `dynamic`, shape/position/size from the solid at now (sphere:
/// position = centre, size = (r,0,0); box: position = centre, size = half extents; cylinder:
/// position = base centre, size = (r,0,h)), velocity_mps = the scripted velocity (zero for a
/// static obstacle), observed_wall_s = now, lifetime_wall_s = wall seconds from now until it
/// vanishes (0: until withdrawn). From its vanishing on: withdrawn = true, the solid where it
/// vanished, zero velocity, observed_wall_s = now, lifetime_wall_s = 0. env::shapeAt(message,
/// position) reproduces the solid, so env::predictedPosition extrapolates it exactly.
std::optional<msg::Obstacle> observe(const config::ScriptedObstacle& o, double epoch_wall_s,
                                     double now_wall_s, double time_scale);

}  // namespace swarm::env
