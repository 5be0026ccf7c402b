#pragma once
/// A vehicle's judgement of its peers' health: lost, heard again, deaf to it, clock offsets,
/// digest mismatches. Clock offsets and the rejoin policy are shared with the monitor
/// (clock_offset.h, rejoin_policy.h). Owns no clock: every call is told the wall time.

#include <map>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "swarm/agent/clock_offset.h"
#include "swarm/agent/log.h"
#include "swarm/agent/peer_table.h"
#include "swarm/agent/transport.h"

namespace swarm::agent {

/// Options of a vehicle's view of its peers' health.
struct PeerHealthOptions {
  /// A peer whose states stop this long (wall) before another peer's latest, without saying it
  /// ended, is lost (PeerTable::silentPeers).
  double peer_silence_wall_s = 1.0;
  /// When no peer at all was heard for this multiple of peer_silence_wall_s, each is lost: this
  /// vehicle is cut off from all, or its reception stalled that long.
  double alone_silence_factor = 3.0;
  /// A gap between two steps longer than this (wall seconds; the loop runs every 5 ms in flight,
  /// every 20 ms on the ground) is a stall of this vehicle, not silence of its peers.
  double loop_stall_wall_s = 0.1;
  /// A digest mismatch lasting longer than this is reported (shorter ones are peers applying a
  /// new static obstacle a moment before or after this vehicle), wall seconds.
  double digest_grace_wall_s = 2.0;
  /// A peer whose states have not listed this vehicle for this long (wall seconds) is sent its
  /// trajectory again.
  double deaf_republish_wall_s = 1.0;
  /// A distrusted peer (digest mismatch, lost, corrected clock) is kept at this multiple of the
  /// separation.
  double distrust_separation_factor = 1.25;
  ClockOffsetOptions clock;
  /// Throws std::invalid_argument naming the bad field and value.
  void validate() const;
};

/// What one review of the inbox found.
struct HealthReview {
  bool changed = false;    ///< knowledge that affects plans changed (lost peers, clocks)
  bool republish = false;  ///< a peer needs this vehicle's trajectory again
};

/// One vehicle's judgement of its peers: lost (silent or reported by the transport), heard
/// again, deaf to this vehicle (its heard list omits it), clock offsets, lasting digest
/// mismatches — each logged once when it begins and when it ends. Not thread-safe: owned by
/// the vehicle loop.
class PeerHealth {
 public:
  PeerHealth(VehicleId self, std::set<VehicleId> roster, PeerHealthOptions options, LogFn log);

  /// Start of a loop iteration: a gap longer than loop_stall_wall_s since the last one was this
  /// vehicle's own stall, so it does not count as the peers' silence.
  void beginStep(double now_wall_s, PeerTable& peers);
  /// After `in` was offered to the table: clock changes, lost and heard-again peers, peers that
  /// became deaf to this vehicle or stopped being so (both change the ranking), peers deaf
  /// to this vehicle for too long. `published` says whether this vehicle has a trajectory out.
  HealthReview review(const Inbox& in, PeerTable& peers, double now_wall_s, bool published);
  /// Logs digest mismatches that lasted beyond the grace period, once each.
  void reviewDigests(const PeerTable& peers, double now_wall_s, const std::string& own_digest);

  /// The peer's latest state does not list this vehicle: it does not hold this vehicle's
  /// trajectory, so it cannot yield to it (a late or one-way DDS handshake).
  bool deafToMe(const Peer& peer) const;
  /// Lost, failed, holding or deaf to this vehicle: it will not give way.
  bool cannotYield(const Peer& peer) const;
  /// What to add to the peer's wall times to read them on this vehicle's clock.
  double clockCorrection_s(const Peer& peer) const { return peer.clock.correction_s(); }
  /// The separation to keep from the peer: wider when it is distrusted, and widened by the
  /// distance a vehicle covers in the clock uncertainty (wall seconds) at `speed_m_per_wall_s`,
  /// its top speed in metres per WALL second (v_max × time scale).
  double separationFrom(const Peer& peer, double separation_m, double speed_m_per_wall_s) const;
  /// A scenario vehicle some peer holds the trajectory of but this one does not, with that peer.
  std::optional<std::pair<VehicleId, VehicleId>> heardOnlyByOthers(const PeerTable& peers) const;
  /// The vehicles whose trajectories this one holds, for its state (finished peers left out: a
  /// finished process leaves the domain, so a later joiner must not wait for it).
  std::vector<VehicleId> heardList(const PeerTable& peers) const;
  /// Scenario vehicles never heard of.
  std::vector<VehicleId> neverHeard(const PeerTable& peers) const;
  const PeerHealthOptions& options() const { return options_; }

 private:
  VehicleId self_;
  std::set<VehicleId> roster_;
  PeerHealthOptions options_;
  LogFn log_;
  double last_step_wall_s_ = 0.0;
  std::set<VehicleId> corrected_;        ///< peers whose clock is being corrected
  std::set<VehicleId> heard_again_;      ///< lost peers heard again since their loss
  std::set<VehicleId> mismatch_logged_;  ///< lasting digest mismatches already reported
  std::map<VehicleId, double> deaf_since_wall_s_;
  std::set<VehicleId> deaf_;  ///< peers deaf to this vehicle at the last review
};

}  // namespace swarm::agent
