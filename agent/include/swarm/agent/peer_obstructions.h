#pragma once
/// How the peers appear to this vehicle as obstructions on its simulated clock: a peer's
/// published trajectory (clock-corrected, at the separation its health calls for), a waiting
/// peer standing at its start, the region a lost peer may be anywhere in, and the starts of
/// scenario vehicles never heard of.

#include <vector>

#include "swarm/agent/peer_health.h"
#include "swarm/agent/peer_table.h"
#include "swarm/config/scenario.h"
#include "swarm/conflict/negotiation.h"
#include "swarm/core/sim_clock.h"

namespace swarm::agent {

/// Options of the lost-peer region.
struct PeerObstructionOptions {
  /// How far ahead (simulated seconds) the path of a lost peer counts as blocked beyond now.
  double lost_lookahead_sim_s = 10.0;
  /// Spacing of the lost path's samples, metres (well inside the separation, so no gap lets
  /// anyone through).
  double lost_sample_spacing_m = 0.3;
  /// How long (simulated seconds) after a lost peer's trajectory ended its path stays blocked.
  double lost_grace_sim_s = 10.0;
  /// Throws std::invalid_argument naming the bad field and value.
  void validate() const;
};

/// Builds obstructions from the peer table. Holds references: the table, health and scenario
/// must outlive it. Not thread-safe.
class PeerObstructions {
 public:
  PeerObstructions(PeerObstructionOptions options, const config::Scenario& scenario,
                   const PeerHealth& health, VehicleId self);

  /// The peer's published trajectory on this vehicle's simulated clock.
  conflict::Obstruction trajectoryOf(const Peer& peer) const;
  /// A lost peer (crashed or cut off): its last position and every point of its path it could
  /// have reached since it was last heard of, up to now plus the look-ahead, blocked at all
  /// times — until its trajectory ended a grace period ago (then only its last position).
  std::vector<conflict::Obstruction> lostRegion(const Peer& peer, double now_wall_s) const;
  /// The peer's trajectory, and its lost region when it is lost.
  std::vector<conflict::Obstruction> of(const Peer& peer, double now_wall_s) const;
  /// Scenario vehicles never heard of may sit at their scenario start (not started, or not yet
  /// discovered): each start blocked, at the distrust separation.
  std::vector<conflict::Obstruction> unheardStarts(const PeerTable& peers, double now_wall_s) const;
  /// What a flying vehicle keeps clear of: every peer (`all`, to validate a new curve) or the
  /// ones it gives way to — lower ids, those that cannot yield; waiting peers stand at their
  /// start (and fly what they published if they cannot hear this vehicle); unheard starts.
  std::vector<conflict::Obstruction> inFlight(const PeerTable& peers, double now_wall_s,
                                              bool all) const;
  /// The vehicle's simulated clock.
  const SimClock& clock() const { return clock_; }

 private:
  PeerObstructionOptions options_;
  const config::Scenario& scenario_;
  const PeerHealth& health_;
  VehicleId self_;
  SimClock clock_;
};

}  // namespace swarm::agent
