#pragma once
/// A deterministic in-process message bus: several Transport endpoints in one process, for unit
/// tests of multi-vehicle logic. Mirrors the DDS QoS the runtime relies on: trajectories are
/// kept per vehicle (a new endpoint receives the latest of each, like TRANSIENT_LOCAL +
/// KEEP_LAST 1), and disconnecting an endpoint reports its vehicle lost to the others. With a
/// latency and a clock set, every sample reaches the other endpoints that long after it was
/// published, in publishing order (what `swarm_launch --inject-delay-ms` does to real packets).

#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <vector>

#include "swarm/agent/transport.h"

namespace swarm::agent {

/// The bus; owns its endpoints. Single-threaded.
class InMemoryBus {
 public:
  /// Decides whether one trajectory sample reaches one endpoint (for loss in tests); default all.
  using Filter = std::function<bool(const msg::Trajectory&, VehicleId receiver)>;

  InMemoryBus();
  ~InMemoryBus();
  InMemoryBus(const InMemoryBus&) = delete;
  InMemoryBus& operator=(const InMemoryBus&) = delete;

  /// A new endpoint for `vehicle`, already holding the latest trajectory of every other vehicle.
  Transport& connect(VehicleId vehicle);
  /// Removes the endpoint of `vehicle`; the others get a lost_vehicles event.
  void disconnect(VehicleId vehicle);
  /// An orderly exit: the endpoint and its latest trajectory go (a DDS writer's TRANSIENT_LOCAL
  /// history leaves with it), and nobody is told the vehicle was lost.
  void leave(VehicleId vehicle);
  void setFilter(Filter f) { filter_ = std::move(f); }
  /// Stamps each state's arrival with this clock (wall seconds) and reports its age at poll, as
  /// the DDS listener does; without one, poll time counts as arrival. A harness that steps its
  /// vehicles at different rates (emulating a loaded machine) sets it, so a slow poller reads
  /// the states' true arrival, not its own lateness.
  void setClock(std::function<double()> now) { now_ = std::move(now); }
  /// Holds every sample for latency_wall_s on the clock before it reaches an endpoint (needs
  /// setClock; 0: delivered at once). Throws std::invalid_argument when negative, not finite or
  /// set without a clock.
  void setLatency(double latency_wall_s);
  /// A late match (a handshake completing, or an endpoint rejoining): every endpoint receives
  /// the latest trajectory of every other vehicle again, through the filter, as TRANSIENT_LOCAL
  /// delivers on matching.
  void replayLatest();
  /// Trajectory samples published so far.
  std::size_t trajectoriesPublished() const { return published_; }

 private:
  class Endpoint;
  void deliver(VehicleId from, const msg::Trajectory& t);
  void deliver(VehicleId from, const msg::VehicleState& s);
  void deliver(VehicleId from, const msg::Obstacle& o);
  /// Runs `hand_over` now, or once the latency has passed.
  void send(std::function<void()> hand_over);
  /// Sends `put` to the inbox of every endpoint but `from`'s that `include` accepts.
  void sendToOthers(VehicleId from, const std::function<bool(VehicleId)>& include,
                    std::function<void(Inbox&)> put);
  /// Hands over every held sample whose latency has passed.
  void releaseDue();

  std::map<VehicleId, std::unique_ptr<Endpoint>> endpoints_;
  std::map<VehicleId, msg::Trajectory> latest_;
  std::map<std::uint32_t, msg::Obstacle> obstacles_;
  Filter filter_;
  std::function<double()> now_;
  double latency_wall_s_ = 0.0;
  /// Samples in flight: when each is due, and what hands it over, in publishing order.
  std::deque<std::pair<double, std::function<void()>>> in_flight_;
  std::size_t published_ = 0;
};

}  // namespace swarm::agent
