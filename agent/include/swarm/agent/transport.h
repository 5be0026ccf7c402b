#pragma once
/// The vehicle's only view of the network: publish domain messages, poll what arrived.

#include <cstdint>
#include <vector>

#include "swarm/msg/messages.h"

namespace swarm::agent {

/// Everything received since the previous poll, in arrival order per kind.
struct Inbox {
  std::vector<msg::Trajectory> trajectories;
  std::vector<msg::VehicleState> states;
  std::vector<msg::Obstacle> obstacles;
  /// Vehicles whose trajectory writer lost liveliness (process died or hung).
  std::vector<VehicleId> lost_vehicles;
  /// Vehicles whose lost trajectory writer asserted liveliness again (a partition healed).
  std::vector<VehicleId> recovered_vehicles;
  /// Samples the transport could not convert (malformed on the wire); counted, never delivered.
  std::uint64_t undecodable = 0;
};

/// Publish/subscribe seam between the decision logic and the middleware. Implementations:
/// FastDdsTransport (agent/dds) and InMemoryBus endpoints (tests). publish* and poll may be
/// called from the vehicle's loop thread only; implementations buffer receptions internally
/// (thread-safe mailbox) so middleware callbacks never run decision logic.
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
