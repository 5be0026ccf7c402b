#pragma once
/// Exports a recording as MCAP with JSON messages in Foxglove's official schemas (embedded
/// verbatim from the pinned npm package @foxglove/schemas), so a run opens in Foxglove: a 3D
/// scene with each layer on its own topic, plottable per-vehicle and swarm topics, events as
/// log lines and the run's metadata.

#include <cstdint>
#include <map>
#include <ostream>
#include <string>

#include "swarm/report/mcap_writer.h"
#include "swarm/report/recording.h"
#include "swarm/report/report_data.h"

namespace swarm::report {

/// How the export samples and what it names.
struct FoxgloveExportOptions {
  ReportOptions sampling;               ///< separation samples and point-cloud voxel grid
  McapWriterOptions mcap;               ///< chunk size
  double scripted_rate_hz = 10.0;       ///< wall-time rate of moving scripted obstacles' updates
  std::string git_version = "unknown";  ///< the tool's version, written to the metadata record
  /// Empty string when valid, else the field and its bad value.
  std::string validate() const;
};

/// Message counts written per topic, for the caller's log line and tests.
struct ExportCounts {
  std::map<std::string, std::uint64_t> per_topic;
};

/// Writes the whole MCAP file to a binary stream (docs/report.md lists the topics):
/// /scene/bounds, /scene/obstacles, /scene/point_cloud, /scene/roadmap (once each);
/// /scene/obstacles/scripted (ground truth over time), /scene/obstacles/observed (per
/// obstacle message); /scene/vehicles, /scene/trajectories; /tf (map→world, world→vehicle_<id>);
/// /vehicle_<id>/pose and /vehicle_<id>/stats per state; /swarm/separation; /events (Log);
/// and a metadata record "swarm_run". Throws std::invalid_argument for invalid options.
ExportCounts writeFoxgloveMcap(const Recording& rec, std::ostream& out,
                               const FoxgloveExportOptions& options = {});

}  // namespace swarm::report
