#pragma once
/// When a participant rejoins the DDS domain for a peer that others hear but it does not
/// (shared by vehicles and monitor). Owns no clock: every call is told the wall time.

#include <optional>
#include <set>
#include <utility>
#include <vector>

#include "swarm/core/types.h"

namespace swarm::agent {

/// Options of the rejoin remedy for a peer others hear but this participant does not.
struct RejoinOptions {
  double first_after_wall_s = 5.0;  ///< wall seconds of waiting before the first rejoin
  double second_factor = 2.0;       ///< the side that does not go first waits this much longer
  double backoff_factor = 2.0;      ///< each further attempt waits this much longer again
  /// Throws std::invalid_argument naming the bad field and value.
  void validate() const;
};

/// When to rejoin: Fast DDS 2.9 does not retry a discovery or security handshake that failed,
/// so a participant that stays deaf to a peer others hear joins again as a new participant. Of a
/// pair the side told `first` rejoins after first_after_wall_s, the other after second_factor ×
/// that (in case the first is not waiting); every further attempt waits backoff_factor times
/// longer, so a slow discovery is not restarted in a loop. Not thread-safe.
class RejoinPolicy {
 public:
  explicit RejoinPolicy(RejoinOptions options = {});

  /// Called while waiting for an unheard peer: true when a rejoin is due now (the wait then
  /// restarts, and the next one is longer).
  bool due(double now_wall_s, bool first);
  /// The peer was heard: the next wait starts from the first delay again.
  void reset();
  /// The wait that preceded the last due rejoin, wall seconds.
  double lastWait_s() const { return last_wait_s_; }

 private:
  RejoinOptions options_;
  std::optional<double> since_wall_s_;
  int attempts_ = 0;
  double last_wait_s_ = 0.0;
};

/// Finds a vehicle that some participant's heard list names but that `known` does not know:
/// alive with a plan this participant never received. Returns (unheard vehicle, who hears it).
/// `heard_lists` pairs each peer with its latest heard list; `roster` limits it to the
/// scenario's vehicles; `self` is skipped.
std::optional<std::pair<VehicleId, VehicleId>> heardOnlyByOthers(
    const std::vector<std::pair<VehicleId, const std::vector<VehicleId>*>>& heard_lists,
    const std::set<VehicleId>& known, const std::set<VehicleId>& roster,
    std::optional<VehicleId> self);

}  // namespace swarm::agent
