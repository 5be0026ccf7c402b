#pragma once
/// What a vehicle knows of the others: their latest valid trajectory and state, and why it
/// distrusts some of them.

#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <string>

#include "swarm/agent/clock_offset.h"
#include "swarm/conflict/negotiation.h"
#include "swarm/msg/messages.h"
#include "swarm/spline/bspline.h"

namespace swarm::agent {

/// One peer's latest knowledge.
struct Peer {
  msg::Trajectory trajectory;
  spline::BSpline curve;       ///< trajectory's spline, knots in simulated seconds
  conflict::PathSamples path;  ///< geometry, recomputed only when the curve's shape changes
  std::optional<msg::VehicleState> state;
  /// Its digest is none this vehicle has held: different seed, config or version — or a new
  /// static obstacle it applied first (transient; the vehicle only reports a lasting one).
  bool digest_mismatch = false;
  bool lost = false;  ///< its writer lost liveliness
  double received_at_s = 0.0;
  double mismatch_since_s = 0.0;  ///< when digest_mismatch last became true
  /// Its clock's offset against this vehicle's, from its states' one-way delays.
  ClockOffsetEstimator clock;
  double state_received_at_s = 0.0;  ///< when its latest state arrived (0: none yet)

  /// Its latest state says it arrived or failed: its process is done and leaves the domain.
  bool saidFinished() const {
    return state && (state->phase == msg::Phase::kArrived || state->phase == msg::Phase::kFailed);
  }
};

/// Counts of what was received and dropped, for the summary and the monitor.
struct ReceptionCounters {
  std::uint64_t trajectories = 0;
  std::uint64_t states = 0;
  std::uint64_t stale = 0;     ///< older or equal revision than known
  std::uint64_t rejected = 0;  ///< failed validation
  std::uint64_t undecodable = 0;
};

/// Latest trajectory per peer, validated. Not thread-safe: owned by the vehicle loop.
class PeerTable {
 public:
  PeerTable(VehicleId self, const std::string& own_digest, ClockOffsetOptions clock = {})
      : self_(self), clock_(clock) {
    own_digests_.insert(own_digest);
  }

  /// Validates and stores t if newer than what is known. Returns true when the table changed.
  /// Rejections are counted and their reason is written to `why` (for the log).
  bool offer(const msg::Trajectory& t, double now_s, std::string& why);
  /// Stores a peer's state (validated), received at received_wall_s (this clock); returns false
  /// and sets `why` when rejected.
  bool offerState(const msg::VehicleState& s, double received_wall_s, std::string& why);
  /// Marks a peer lost; returns true when it was known and not yet lost.
  bool markLost(VehicleId id);

  /// Peers not yet lost whose states stopped without their last state saying they arrived or
  /// failed (a process that ended in order says so first): more than silence_s before the
  /// freshest state of any peer, or more than alone_silence_s before now. Silence is measured
  /// against the others because a vehicle whose own reception stalls (a loaded machine: its
  /// transport threads starved while its loop ran) hears every peer stop at once; only when
  /// nobody is heard for alone_silence_s (cut off from all, or the last one left died) does the
  /// clock alone decide.
  std::vector<VehicleId> silentPeers(double now_s, double silence_s, double alone_silence_s) const;
  /// Whether the peer's states stopped at least silence_s before the freshest state of any
  /// peer, or it never sent one: what a transport's report of a lapsed writer must agree with.
  bool statesStopped(VehicleId id, double silence_s) const;
  /// This vehicle was not listening for gap_s (its own loop stalled): that time does not count
  /// as the peers' silence.
  void forgiveSilence(double gap_s);
  void countUndecodable(std::uint64_t n) { counters_.undecodable += n; }
  /// This vehicle's digest changed (a new static obstacle): peers holding this or any earlier
  /// digest of this vehicle are consistent with it (some just apply the update later).
  void addOwnDigest(const std::string& digest, double now_s);

  const std::map<VehicleId, Peer>& peers() const { return peers_; }
  const ReceptionCounters& counters() const { return counters_; }

 private:
  /// When the freshest state of any peer arrived (0 when none did): silence is measured
  /// against it (silentPeers, statesStopped).
  double freshestState_s() const;

  VehicleId self_;
  ClockOffsetOptions clock_;
  std::set<std::string> own_digests_;
  std::map<VehicleId, Peer> peers_;
  ReceptionCounters counters_;
};

}  // namespace swarm::agent
