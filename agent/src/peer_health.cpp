#include "swarm/agent/peer_health.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "swarm/agent/rejoin_policy.h"
#include "swarm/core/format.h"

namespace swarm::agent {

void PeerHealthOptions::validate() const {
  const auto check = [](double v, double min, const char* name) {
    if (!(v > min) || !std::isfinite(v)) {
      throw std::invalid_argument(std::string("peer health: ") + name +
                                  " must be finite and above " + core::fmt(min) + " (" +
                                  core::fmt(v) + ")");
    }
  };
  check(peer_silence_wall_s, 0.0, "peer_silence_wall_s");
  check(alone_silence_factor, 1.0 - 1e-12, "alone_silence_factor");
  check(loop_stall_wall_s, 0.0, "loop_stall_wall_s");
  check(digest_grace_wall_s, 0.0, "digest_grace_wall_s");
  check(deaf_republish_wall_s, 0.0, "deaf_republish_wall_s");
  check(distrust_separation_factor, 0.0, "distrust_separation_factor");
  clock.validate();
}

PeerHealth::PeerHealth(VehicleId self, std::set<VehicleId> roster, PeerHealthOptions options,
                       LogFn log)
    : self_(self), roster_(std::move(roster)), options_(options), log_(std::move(log)) {
  options_.validate();
}

void PeerHealth::beginStep(double now_wall_s, PeerTable& peers) {
  if (last_step_wall_s_ > 0.0 && now_wall_s - last_step_wall_s_ > options_.loop_stall_wall_s) {
    peers.forgiveSilence(now_wall_s - last_step_wall_s_);
  }
  last_step_wall_s_ = now_wall_s;
}

HealthReview PeerHealth::review(const Inbox& in, PeerTable& peers, double now_wall_s,
                                bool published) {
  HealthReview r;
  // Clock offsets, logged when they begin and end.
  for (const auto& [pid, peer] : peers.peers()) {
    const bool off = peer.clock.corrected();
    if (off && corrected_.insert(pid).second) {
      log_("error", "CLOCK OFFSET: vehicle " + std::to_string(pid.value()) + "'s states arrive " +
                        core::fmt(peer.clock.correction_s()) + " s off this clock (tolerance " +
                        core::fmt(options_.clock.tolerance_wall_s) +
                        " s): reading its trajectories shifted by that much, at a wider "
                        "separation");
      r.changed = true;
    } else if (!off && corrected_.erase(pid)) {
      log_("info", "vehicle " + std::to_string(pid.value()) + "'s clock agrees again");
      r.changed = true;
    }
  }
  // Deafness ranks a peer (cannotYield): when a peer starts or stops listing this vehicle, the
  // ranking changed and the negotiation must run again. Without this, a pair that heard each
  // other only after both had rescaled kept a rank one of them computed while the other was
  // still deaf (thesis_table41: vehicles 4 and 5 ended with each other's knot shifts).
  std::set<VehicleId> deaf;
  for (const auto& [pid, peer] : peers.peers()) {
    if (deafToMe(peer)) deaf.insert(pid);
  }
  if (deaf != deaf_) {
    deaf_ = std::move(deaf);
    r.changed = true;
  }
  // A peer whose states have not listed this vehicle for a while lacks its trajectory (it never
  // arrived, or the peer declared this vehicle lost under loss and waits for a newer one).
  // Shorter gaps are the normal lag between a trajectory and the next state.
  bool deaf_too_long = false;
  for (const auto& [pid, peer] : peers.peers()) {
    if (!published || !deafToMe(peer)) {
      deaf_since_wall_s_.erase(pid);
      continue;
    }
    const double since = deaf_since_wall_s_.emplace(pid, now_wall_s).first->second;
    deaf_too_long = deaf_too_long || now_wall_s - since >= options_.deaf_republish_wall_s;
  }
  if (deaf_too_long) {
    log_("debug", "a peer has not listed this vehicle as heard for " +
                      core::fmt(options_.deaf_republish_wall_s) + " s: republishing");
    deaf_since_wall_s_.clear();
    r.republish = true;
  }
  // A lost peer heard again (partition healed, process restarted) counts as back only once a
  // trajectory of it arrives; both sides republish theirs so that happens at once.
  std::vector<VehicleId> heard = in.recovered_vehicles;
  for (const msg::VehicleState& s : in.states) heard.push_back(s.vehicle);
  for (VehicleId back : heard) {
    const auto it = peers.peers().find(back);
    if (it == peers.peers().end() || !it->second.lost || !heard_again_.insert(back).second) {
      continue;
    }
    log_("info", "vehicle " + std::to_string(back.value()) +
                     " is heard again: republishing this trajectory for it");
    r.republish = r.republish || published;
  }
  // A writer's lapsed liveliness is believed only when the peer's states stopped too, for half
  // the silence and against the freshest peer's: a receiver whose own DDS threads stall hears
  // every writer lapse at once (swarm64: 25 live peers "lost" in one millisecond, whose last
  // plans then stood in others' way) while their states had been as fresh as anyone's. A real
  // loss stops the states as well, and silentPeers finds it within the silence all the same.
  std::vector<VehicleId> lost_now;
  for (VehicleId v : in.lost_vehicles) {
    if (peers.statesStopped(v, 0.5 * options_.peer_silence_wall_s)) lost_now.push_back(v);
  }
  for (VehicleId v :
       peers.silentPeers(now_wall_s, options_.peer_silence_wall_s,
                         options_.alone_silence_factor * options_.peer_silence_wall_s))
    lost_now.push_back(v);
  for (VehicleId lost : lost_now) {
    if (peers.markLost(lost)) {
      heard_again_.erase(lost);
      r.changed = true;
      log_("warn", "vehicle " + std::to_string(lost.value()) +
                       " lost liveliness: keeping its last trajectory as an obstacle");
    }
  }
  return r;
}

void PeerHealth::reviewDigests(const PeerTable& peers, double now_wall_s,
                               const std::string& own_digest) {
  for (const auto& [pid, peer] : peers.peers()) {
    if (!peer.digest_mismatch) {
      mismatch_logged_.erase(pid);
    } else if (now_wall_s - peer.mismatch_since_s > options_.digest_grace_wall_s &&
               mismatch_logged_.insert(pid).second) {
      log_("error", "ROADMAP DIGEST MISMATCH: vehicle " + std::to_string(pid.value()) + " has " +
                        peer.trajectory.roadmap_digest + ", this vehicle " + own_digest +
                        " (different seed, config or version): treating it as an unknown "
                        "obstacle");
    }
  }
}

bool PeerHealth::deafToMe(const Peer& peer) const {
  return peer.state && !peer.lost &&
         !std::binary_search(peer.state->heard.begin(), peer.state->heard.end(), self_);
}

bool PeerHealth::cannotYield(const Peer& peer) const {
  const msg::TrajectoryStatus st = peer.trajectory.status;
  return peer.lost || st == msg::TrajectoryStatus::kFailed ||
         st == msg::TrajectoryStatus::kHolding || deafToMe(peer);
}

double PeerHealth::separationFrom(const Peer& peer, double separation_m,
                                  double speed_m_per_wall_s) const {
  const bool distrust = peer.digest_mismatch || peer.lost || peer.clock.corrected();
  return separation_m * (distrust ? options_.distrust_separation_factor : 1.0) +
         speed_m_per_wall_s * peer.clock.uncertainty_s();
}

std::optional<std::pair<VehicleId, VehicleId>> PeerHealth::heardOnlyByOthers(
    const PeerTable& peers) const {
  std::vector<std::pair<VehicleId, const std::vector<VehicleId>*>> lists;
  std::set<VehicleId> known;
  for (const auto& [pid, peer] : peers.peers()) {
    known.insert(pid);
    // A lost peer's last trajectory is known (and avoided conservatively); only a plan never
    // received is blind.
    if (!peer.lost && peer.state) lists.emplace_back(pid, &peer.state->heard);
  }
  return agent::heardOnlyByOthers(lists, known, roster_, self_);
}

std::vector<VehicleId> PeerHealth::heardList(const PeerTable& peers) const {
  std::vector<VehicleId> out;
  for (const auto& [pid, peer] : peers.peers()) {
    const bool finished =
        peer.trajectory.status == msg::TrajectoryStatus::kFailed || peer.saidFinished();
    if (!peer.lost && !finished) out.push_back(pid);
  }
  return out;
}

std::vector<VehicleId> PeerHealth::neverHeard(const PeerTable& peers) const {
  std::vector<VehicleId> out;
  for (VehicleId v : roster_) {
    if (v != self_ && peers.peers().count(v) == 0) out.push_back(v);
  }
  return out;
}

}  // namespace swarm::agent
