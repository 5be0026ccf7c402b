#pragma once
/// The run report as one typed value: what the monitor computes, writes (report.json and the
/// recording's summary line) and what the launcher, the report tool, the tests and the benches
/// read back. The JSON form is a user-facing format (docs/recording-format.md): to_json writes
/// exactly its keys; from_json requires every key (null where a value may be absent) and throws
/// RunReportError naming the first missing or ill-typed one, so no reader falls back on a
/// silent default.

#include <array>
#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "swarm/core/types.h"

namespace swarm::monitor {

/// A report that is not valid JSON of the report format (the message names the key).
class RunReportError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// How a vehicle's final trajectory differs from its first; present only for a vehicle whose
/// final trajectory did not fail. Written flat into the vehicle's entry.
struct TimingChange {
  std::vector<double> knots_initial;  ///< knots of the first trajectory heard, simulated s
  std::vector<double> knots_final;    ///< knots of the last one
  double stretch_factor = 1.0;        ///< final duration / first duration (1 if the first is 0)
  double delay_s = 0.0;               ///< start of the final knots minus start of the first
  bool rescaled = false;              ///< the knots changed at all
  double duration_s = 0.0;            ///< final duration, simulated s
  std::string roadmap_digest;         ///< digest of the roadmap the final trajectory used
};

/// One scenario vehicle the monitor heard from ("per_vehicle" entry, keyed by its id).
struct VehicleReport {
  std::uint64_t trajectory_messages = 0;
  std::uint64_t state_messages = 0;
  std::uint32_t timing_revisions = 0;  ///< accepted trajectories whose timing changed
  std::string phase;                   ///< msg::toString of the last phase, or "unknown"
  bool lost = false;
  std::optional<double> max_flown_acceleration_mps2;  ///< simulated units; null before two
  std::optional<double> max_flown_speed_mps;          ///< simulated units; null if never flying
  std::optional<double> clock_offset_s;               ///< null with too few states
  std::optional<TimingChange> timing;                 ///< absent for a failed trajectory
  /// Simulated seconds from launch to arrival; the key is absent unless it arrived.
  std::optional<double> arrival_time_s;
};

/// The closest approach of two vehicles ("min_separation_at").
struct ClosestApproach {
  std::array<VehicleId, 2> vehicles{VehicleId(0), VehicleId(0)};
  double time_s = 0.0;  ///< sender wall clock
};

/// Messages the referee dropped, counted ("dropped_messages").
struct DroppedMessages {
  std::uint64_t total = 0;
  std::map<std::string, std::uint64_t> by_kind;    ///< "trajectory", "state", "obstacle"
  std::map<std::string, std::uint64_t> by_reason;  ///< validator message -> count
  std::map<std::string, std::uint64_t> by_sender;  ///< "vehicle 3", "obstacle 55" -> count
};

/// One sender of messages the referee dropped for one cause ("rejected_senders" and
/// "unknown_vehicle_senders" entries), so each cause names who sent it apart from the others.
struct DroppedSender {
  std::string kind;      ///< "trajectory", "state" or "obstacle"
  std::uint32_t id = 0;  ///< the vehicle id the messages claimed (the obstacle id for obstacles)
  std::string sender;    ///< writer GUID; "" where the transport names none (obstacles)
  std::uint64_t messages = 0;
};

/// A second writer that claimed a vehicle id bound to another participant
/// ("duplicate_writers" entry): none of its samples reached the record.
struct DuplicateWriter {
  VehicleId vehicle{0};
  std::string sender;        ///< GUID of the refused writer
  std::string bound_sender;  ///< GUID prefix of the participant the id is bound to
  std::uint64_t messages = 0;
};

/// The report of one run (see docs/recording-format.md for every field). std::nullopt is
/// written as null: a minimum over nothing, or a time never reached.
struct RunReport {
  std::string scenario;
  std::uint64_t vehicles = 0;  ///< scenario vehicles
  int arrived = 0;
  std::vector<VehicleId> failed;
  int collisions = 0;  ///< vehicle contacts, plus one if any state touched an obstacle
  int vehicle_contacts = 0;
  std::uint64_t obstacle_contact_samples = 0;
  int separation_violations = 0;
  std::optional<double> min_separation_m;
  std::optional<ClosestApproach> min_separation_at;
  double required_separation_m = 0.0;
  std::optional<double> min_obstacle_clearance_m;
  std::optional<double> min_static_obstacle_clearance_m;
  std::optional<double> min_dynamic_obstacle_clearance_m;
  /// Per scripted obstacle id; null when it never coexisted with a flown state.
  std::map<std::uint32_t, std::optional<double>> obstacle_clearance_m;
  std::optional<double> launch_epoch_s;
  double safety_distance_m = 0.0;
  bool roadmap_digests_equal = false;
  std::vector<std::string> roadmap_digests;
  std::optional<double> agreement_time_s;  ///< wall s from first trajectory to last retiming
  std::optional<double> makespan_s;        ///< simulated s from first launch to last arrival
  std::optional<double> makespan_wall_s;
  std::uint64_t trajectory_messages = 0;
  double trajectory_bytes_mean = 0.0;
  double dense_equivalent_bytes_mean = 0.0;  ///< the same paths sampled at 50 Hz
  std::uint64_t state_messages = 0;
  std::uint64_t rejected_messages = 0;
  /// Who sent the messages a validator rejected, per kind, claimed id and writer.
  std::vector<DroppedSender> rejected_senders;
  std::uint64_t undecodable_messages = 0;
  std::uint64_t unknown_vehicle_messages = 0;
  /// Who sent the valid messages for ids the scenario does not list, as rejected_senders.
  std::vector<DroppedSender> unknown_vehicle_senders;
  /// Samples refused because a second writer claimed a bound id, and who sent them.
  std::uint64_t duplicate_writer_messages = 0;
  std::vector<DuplicateWriter> duplicate_writers;
  /// Samples refused under DDS Security because their writer's partition is not the claimed
  /// vehicle's own (each listed in dropped_messages with its sender's GUID).
  std::uint64_t partition_mismatch_messages = 0;
  DroppedMessages dropped_messages;
  std::vector<VehicleId> clock_offset_suspects;
  double clock_offset_tolerance_s = 0.0;
  double monitor_wall_s = 0.0;
  std::map<VehicleId, VehicleReport> per_vehicle;
  /// Set by swarm_monitor in report.json only (the recording's summary line has no such key).
  std::optional<bool> timed_out;

  /// True when every vehicle arrived with no collision and no separation violation.
  bool succeeded() const {
    return arrived >= 0 && static_cast<std::uint64_t>(arrived) == vehicles && collisions == 0 &&
           separation_violations == 0;
  }
};

/// Writes the report format's keys (see the file comment).
void to_json(nlohmann::json& j, const RunReport& r);
/// Reads the report format; throws RunReportError naming the first missing or ill-typed key.
void from_json(const nlohmann::json& j, RunReport& r);

/// Reads and parses a report.json; throws RunReportError when the file is missing, is not
/// JSON or is not a report (the message names the path and the key).
RunReport loadRunReport(const std::string& path);

}  // namespace swarm::monitor
