#pragma once
/// The vehicle's only view of the network: publish domain messages, poll what arrived.

#include <cstdint>
#include <string>
#include <vector>

#include "swarm/msg/messages.h"

namespace swarm::agent {

/// A sample refused because another sender is bound to the vehicle id it claims
/// (agent/sender_binding.h): never delivered, reported so it is counted and flagged.
struct DuplicateWriterSample {
  VehicleId vehicle;
  std::string kind;          ///< "trajectory" or "state"
  std::string sender;        ///< GUID of the refused writer
  std::string bound_sender;  ///< GUID prefix of the participant bound to the id
};

/// A sample refused under DDS Security because its writer's partition is not the vehicle's
/// own (docs/security.md): the identity that sent it may not speak for that id.
struct PartitionMismatchSample {
  VehicleId vehicle;
  std::string kind;              ///< "trajectory" or "state"
  std::string sender;            ///< GUID of the refused writer
  std::string sender_partition;  ///< the writer's partitions, e.g. "vehicle_3"
};

/// Everything received since the previous poll, in arrival order per kind.
struct Inbox {
  /// When state i arrived on a reader's clock that reads now_wall_s at poll.
  double stateReceivedWall_s(std::size_t i, double now_wall_s) const {
    return i < state_ages_wall_s.size() ? now_wall_s - state_ages_wall_s[i] : now_wall_s;
  }

  std::vector<msg::Trajectory> trajectories;
  /// GUID of each trajectory's writer, index for index; empty where the transport has no
  /// writers to name (the in-memory bus).
  std::vector<std::string> trajectory_writers;
  std::vector<msg::VehicleState> states;
  /// GUID of each state's writer, as trajectory_writers.
  std::vector<std::string> state_writers;
  /// How long before poll each state reached the transport (its DDS listener), wall seconds,
  /// index for index; empty where the transport does not stamp (the in-memory bus: poll time
  /// counts). A reader's loop that stalled (a long re-route under load) then polled reads the
  /// states' true arrival, not its own lateness: a peer that left during a 53 s stall looked
  /// 37 s off this clock when the poll time stood for arrival (issue 12, swarm32).
  std::vector<double> state_ages_wall_s;
  std::vector<msg::Obstacle> obstacles;
  /// Vehicles whose trajectory writer lost liveliness (process died or hung).
  std::vector<VehicleId> lost_vehicles;
  /// Vehicles whose lost trajectory writer asserted liveliness again (a partition healed).
  std::vector<VehicleId> recovered_vehicles;
  /// Samples the transport could not convert (malformed on the wire); counted, never delivered.
  std::uint64_t undecodable = 0;
  /// Samples refused because a second writer claimed a bound vehicle id.
  std::vector<DuplicateWriterSample> duplicate_writers;
  /// Samples refused because their writer's partition does not bind it to the claimed id.
  std::vector<PartitionMismatchSample> partition_mismatches;
};

/// Publish/subscribe seam between the decision logic and the middleware. Implementations:
/// FastDdsTransport (agent/dds) and InMemoryBus endpoints (tests). poll and rejoin are called
/// from the vehicle's loop thread; publish* from it too, and publishState also from the
/// process's heartbeat thread (state_beacon.h): FastDdsTransport serialises publishing against
/// rejoin; the in-memory bus is driven from one thread only. Implementations buffer receptions
/// internally (thread-safe mailbox) so middleware callbacks never run decision logic.
class Transport {
 public:
  virtual ~Transport() = default;
  virtual void publishTrajectory(const msg::Trajectory& t) = 0;
  virtual void publishState(const msg::VehicleState& s) = 0;
  virtual void publishObstacle(const msg::Obstacle& o) = 0;
  /// Moves everything received since the last call out of the mailbox.
  virtual Inbox poll() = 0;
  /// The remedy for a peer that stays unheard although others hear it: leaves the domain and
  /// joins it again as a new participant, so discovery and authentication start afresh with
  /// everyone, and returns true; nothing published is carried over (the caller publishes
  /// again). Returns false, doing nothing, where the middleware keeps retrying by itself and a
  /// rejoin would only restart a discovery in progress (Fast DDS without security: its
  /// announcements repeat; under heavy loss a rejoin made things worse). Throws
  /// std::runtime_error when the middleware refuses.
  virtual bool rejoin() = 0;
};

}  // namespace swarm::agent
