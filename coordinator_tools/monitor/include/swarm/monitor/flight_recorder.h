#pragma once
/// The monitor's logic, free of DDS: records every message it is handed to a line-oriented
/// recording and computes the run's report from the flown states (not from the plans).

#include <functional>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>
#include <set>
#include <string>
#include <tuple>

#include "swarm/agent/clock_offset.h"
#include "swarm/agent/transport.h"
#include "swarm/config/scenario.h"
#include "swarm/env/obstacle_script.h"
#include "swarm/monitor/run_report.h"
#include "swarm/plan/pipeline.h"

namespace swarm::monitor {

/// Bytes one trajectory takes on the wire (injected: the DDS adapter knows).
using WireSizeFn = std::function<std::size_t(const msg::Trajectory&)>;
/// Log sink (level name, line); the monitor passes the cli log facade, tests a collector.
using LogFn = std::function<void(const std::string& level, const std::string& line)>;

/// Tunables of the referee. validate() names the first bad field.
struct MonitorOptions {
  /// A vehicle whose estimated clock offset exceeds this (either sign) is a suspect. The swarm
  /// assumes synchronised clocks (NTP or PTP keep hosts within milliseconds; containers share
  /// the host's clock), and the launch agreement leaves launch_guard_s (1 s by default) of
  /// margin: a quarter of it is far above honest clock error plus DDS delivery jitter on a
  /// loaded host (tens of milliseconds), yet small enough to flag an offset before it eats
  /// into the guard.
  double clock_offset_tolerance_s = 0.25;
  /// States a vehicle must have sent before its offset is estimated (fewer are noise).
  std::size_t clock_offset_min_states = 5;
  /// Wall seconds between two log/event lines about dropped messages from one sender; the
  /// counts in the report stay exact, so a flood of bad messages cannot flood the recording.
  double drop_log_period_s = 1.0;

  /// Throws std::invalid_argument naming the first bad field and its value.
  void validate() const;
};

/// Live figures for progress displays.
struct Progress {
  struct Vehicle {
    msg::Phase phase = msg::Phase::kPlanning;
    double progress = 0.0;  ///< fraction of the trajectory flown, 0..1
    double eta_s = 0.0;     ///< wall seconds to arrival, when flying
    std::uint32_t revision = 0;
  };
  std::map<VehicleId, Vehicle> vehicles;
  double min_separation_m = 0.0;  ///< so far, from flown states (+inf before two are seen)
};

/// One observed position of a vehicle.
struct Sample {
  double t_s;  ///< sender wall clock
  Vec3 p_m;
};

/// Records a run; not thread-safe (the monitor's loop owns it).
///
/// Recording format (one JSON object per line, documented in docs/recording-format.md):
/// a "header" line, then "trajectory", "state", "obstacle" and "event" lines in receive order,
/// each with "recv_time_s", and a final "summary" line holding the report.
///
/// The recorder is the referee: it validates every message (msg validators, scenario vehicle
/// ids) and drops, counts and logs the bad ones with their sender (vehicle id and writer GUID);
/// rejected messages, messages for ids outside the scenario and samples the transport refused
/// because a second writer claimed a bound id are each listed apart with their senders, so the
/// record holds only what each vehicle's bound writer published; obstacle clearance is taken
/// against the ground truth (scenario obstacles and the scripted ones played by
/// env/obstacle_script.h from the epoch the committed trajectories give), never against what
/// the vehicles were told.
///
/// Clock offset estimator: per vehicle, the vehicles' own estimator (agent::ClockOffsetEstimator:
/// the minimum over its states of receive time − the state's time_s, which load and queueing
/// cannot raise) over the whole run, minus the median of those estimates over all vehicles, so
/// the least latency and the monitor's own clock error, common to everyone, cancel. The referee
/// flags at clock_offset_tolerance_s, below the vehicles' shifting tolerance, so an offset is
/// reported before vehicles start reading a peer shifted. Limits: it measures offsets
/// RELATIVE to the median vehicle (a majority of synchronised clocks is assumed, so a single
/// clock ahead or behind is flagged alone); an
/// offset shared by all vehicles is invisible; a vehicle behind a consistently slower link
/// looks offset by its extra latency; the receive time is quantised by the monitor's loop
/// period; vehicles with fewer than clock_offset_min_states states get no estimate.
class FlightRecorder {
 public:
  /// Writes the header line. Throws std::invalid_argument for invalid options.
  /// `world` is the monitor's own: static obstacles it hears of are applied to it as every
  /// vehicle does, so the report can check the vehicles' roadmap digests against it.
  FlightRecorder(const config::Scenario& scenario, plan::World& world, std::ostream& out,
                 WireSizeFn wire_size, double start_time_s, const MonitorOptions& options = {},
                 LogFn log = {});

  /// Records and accounts for everything in `in`, received at now_s (wall clock).
  void ingest(const agent::Inbox& in, double now_s);
  /// True once every scenario vehicle has arrived or failed.
  bool allDone() const;
  /// A scenario vehicle some vehicle heard lately lists as heard while the monitor has received
  /// nothing from it for kSilentWall_s (a discovery or handshake with the monitor that did not
  /// complete, also after the vehicle rejoined as a new participant). Vehicles that have arrived
  /// or failed are left out: nothing more is needed from them.
  std::optional<VehicleId> heardOnlyByVehicles(double now_s) const;
  /// Silence after which a vehicle others hear counts as unheard here: 40 beacons at 20 Hz.
  static constexpr double kSilentWall_s = 2.0;
  Progress progress(double now_s) const;
  /// The report (see docs/recording-format.md for every field); also written as the summary
  /// line by finish().
  RunReport report(double now_s) const;
  /// Writes an event line per clock offset suspect, then the summary line; returns the report.
  RunReport finish(double now_s);

 private:
  struct VehicleRecord {
    std::vector<Sample> samples;
    std::optional<msg::Trajectory> trajectory;
    std::optional<msg::Trajectory> first_trajectory;
    std::optional<msg::VehicleState> last_state;
    /// Wall time of the latest accepted trajectory or state.
    std::optional<double> last_heard_s;
    std::uint64_t trajectory_messages = 0;
    std::uint64_t state_messages = 0;
    std::uint32_t timing_revisions = 0;
    std::optional<double> launch_wall_s;
    std::optional<double> arrival_wall_s;
    bool lost = false;
    /// One-way delays of every accepted state (clock offset estimate); empty until the first.
    std::optional<agent::ClockOffsetEstimator> clock;
    /// Largest |Δv|/Δt and |v| between/over consecutive flying states, simulated units.
    std::optional<double> max_flown_acceleration_mps2;
    std::optional<double> max_flown_speed_mps;
  };
  /// Smallest clearances of the flown states to the ground-truth obstacles.
  struct Clearances {
    double all_m = std::numeric_limits<double>::infinity();
    double static_m = std::numeric_limits<double>::infinity();
    double dynamic_m = std::numeric_limits<double>::infinity();
    std::map<std::uint32_t, double> scripted_m;  ///< per scripted obstacle id
    std::uint64_t contact_samples = 0;           ///< states closer than r_u to a surface
  };
  /// Rate limiting of the drop log, per sender.
  struct DropLog {
    double next_s = 0.0;
    std::uint64_t suppressed = 0;
  };
  /// `writer`: the sample's writer GUID ("" where the transport names none).
  void onTrajectory(const msg::Trajectory& t, const std::string& writer, double now_s);
  void onState(const msg::VehicleState& s, const std::string& writer, double now_s);
  /// Records a sample refused because a second writer claimed a bound id.
  void onDuplicateWriter(const agent::DuplicateWriterSample& d, double now_s);
  /// Records a sample refused because its writer's partition is not the vehicle's own.
  void onPartitionMismatch(const agent::PartitionMismatchSample& m, double now_s);
  void onObstacle(const msg::Obstacle& o, double now_s);
  /// Counts, logs (rate-limited) and records one dropped message.
  void drop(const std::string& kind, const std::string& sender, std::optional<VehicleId> vehicle,
            const std::string& reason, double now_s);
  Clearances clearances() const;
  /// Estimated clock offset per vehicle with enough states (see the class comment).
  std::map<VehicleId, double> clockOffsets() const;

  const config::Scenario& scenario_;
  plan::World& world_;
  std::set<std::uint32_t> applied_static_;
  /// The scenario's own obstacles: the first this many shapes of the world's map. Obstacles
  /// applied later exist only from their appearance, so they are measured in time (the script)
  /// rather than against every sample of the run.
  std::size_t scenario_shapes_ = 0;
  std::ostream& out_;
  WireSizeFn wire_size_;
  double start_time_s_;
  MonitorOptions options_;
  LogFn log_;
  env::LaunchEpoch epoch_;
  std::map<VehicleId, VehicleRecord> vehicles_;
  std::set<VehicleId> expected_;
  std::uint64_t trajectory_messages_ = 0;
  std::uint64_t trajectory_bytes_ = 0;
  std::uint64_t dense_bytes_ = 0;
  std::uint64_t undecodable_ = 0;
  /// Dropped messages of one cause per sender: (kind, claimed id, writer GUID) -> count.
  using SenderCounts = std::map<std::tuple<std::string, std::uint32_t, std::string>, std::uint64_t>;
  SenderCounts rejected_;         ///< refused by a validator
  SenderCounts unknown_vehicle_;  ///< valid, for an id the scenario does not list
  /// Second writers per (vehicle, writer GUID): bound participant and samples refused.
  std::map<std::pair<VehicleId, std::string>, std::pair<std::string, std::uint64_t>>
      duplicate_writers_;
  std::uint64_t duplicate_writer_messages_ = 0;
  std::uint64_t partition_mismatch_messages_ = 0;
  std::uint64_t dropped_ = 0;
  std::map<std::string, std::uint64_t> dropped_by_kind_;
  std::map<std::string, std::uint64_t> dropped_by_reason_;
  std::map<std::string, std::uint64_t> dropped_by_sender_;
  std::map<std::string, DropLog> drop_log_;
  std::optional<double> first_trajectory_s_;
  std::optional<double> last_timing_change_s_;
  double live_min_separation_m_ = std::numeric_limits<double>::infinity();
};

/// Minimum distance between two sampled tracks over the times both are known, interpolating
/// linearly between samples and holding the last position after a track ends.
double minTrackSeparation(const std::vector<Sample>& a, const std::vector<Sample>& b,
                          double* at_time_s = nullptr);

}  // namespace swarm::monitor
