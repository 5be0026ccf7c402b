#pragma once
/// Reads a recording.jsonl written by swarm_monitor (docs/recording-format.md) into values.

#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "swarm/core/types.h"
#include "swarm/monitor/run_report.h"

namespace swarm::report {

/// One trajectory revision as received: a clamped B-spline in simulated seconds.
struct TrajectoryRevision {
  double recv_time_s = 0.0;
  int vehicle = 0;
  int revision = 0;
  std::string status;
  double start_time_s = 0.0;  ///< wall time of knot 0
  double time_scale = 1.0;    ///< wall = start_time_s + knot / time_scale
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
  std::string phase;
};

/// A whole recording: the header, every revision and state in receive order, the summary.
struct Recording {
  std::string path;
  nlohmann::json header;
  std::vector<TrajectoryRevision> trajectories;
  std::vector<StateSample> states;
  std::vector<nlohmann::json> obstacles;     ///< `obstacle` lines, unchanged
  std::vector<nlohmann::json> events;        ///< `event` lines, unchanged
  std::optional<monitor::RunReport> report;  ///< the summary's report; none when cut short
  std::vector<int> vehicleIds() const;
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
