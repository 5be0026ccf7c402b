#pragma once
/// Reads a recording.jsonl written by swarm_monitor (docs/recording-format.md) into values.

#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "swarm/config/scenario.h"
#include "swarm/core/types.h"
#include "swarm/env/obstacles.h"
#include "swarm/monitor/run_report.h"
#include "swarm/msg/messages.h"

namespace swarm::report {

/// One trajectory revision as received: a clamped B-spline in simulated seconds.
struct TrajectoryRevision {
  double recv_time_s = 0.0;
  int vehicle = 0;
  int revision = 0;
  std::string status;
  double launch_time_s = 0.0;  ///< wall time the vehicle launches on this plan (0: not recorded)
  double start_time_s = 0.0;   ///< wall time of knot 0
  double time_scale = 1.0;     ///< wall = start_time_s + knot / time_scale
  int degree = 3;
  std::vector<Vec3> control_points;
  std::vector<double> knots;
};

/// One flown state sample.
struct StateSample {
  double recv_time_s = 0.0;
  int vehicle = 0;
  double time_s = 0.0;  ///< sender's wall clock
  double sim_time_s = 0.0;
  Vec3 position = Vec3::Zero();
  Vec3 velocity_wall_mps = Vec3::Zero();  ///< metres per wall second (zero if not recorded)
  std::string phase;
};

/// One obstacle observation the monitor received (an `obstacle` line).
struct ObstacleObservation {
  double recv_time_s = 0.0;
  msg::Obstacle obstacle;  ///< observed_wall_s / lifetime_wall_s from observed_time_s / lifetime_s
};

/// A whole recording: the header, every revision and state in receive order, the summary.
struct Recording {
  std::string path;
  nlohmann::json header;
  std::vector<TrajectoryRevision> trajectories;
  std::vector<StateSample> states;
  std::vector<nlohmann::json> obstacles;           ///< `obstacle` lines, unchanged
  std::vector<env::Shape> static_shapes;           ///< the header's `obstacles`, parsed
  std::vector<config::ScriptedObstacle> scripted;  ///< the header's `scripted_obstacles`
  std::vector<ObstacleObservation> observed;       ///< the `obstacle` lines, parsed
  std::vector<nlohmann::json> events;              ///< `event` lines, unchanged
  std::optional<monitor::RunReport> report;        ///< the summary's report; none when cut short
  /// Scenario vehicle ids in ascending order.
  std::vector<int> vehicleIds() const;
  /// The swarm's launch epoch (wall s): the summary's launch_epoch_s, else the earliest
  /// launch_time_s of the committed trajectories; nullopt when neither is known.
  std::optional<double> launchEpoch_s() const;
};

/// The outcome of loading: a recording, or an error naming the file and line.
struct LoadResult {
  bool ok = false;
  std::string error;  ///< "path:line: reason" when !ok
  Recording recording;
};

/// Reads and validates a recording; malformed input is reported in the result, never thrown.
LoadResult loadRecording(const std::string& path);

}  // namespace swarm::report
