#include "swarm/agent/peer_table.h"

#include <algorithm>
#include <vector>

#include "swarm/msg/validate.h"
#include "swarm/spline/thesis_spline.h"

namespace swarm::agent {

bool PeerTable::offer(const msg::Trajectory& t, double now_s, std::string& why) {
  ++counters_.trajectories;
  if (t.vehicle == self_) {
    ++counters_.rejected;
    why = "claims this vehicle's own id " + std::to_string(self_.value());
    return false;
  }
  why = msg::validateTrajectory(t, now_s);
  if (!why.empty()) {
    ++counters_.rejected;
    return false;
  }
  auto it = peers_.find(t.vehicle);
  if (it != peers_.end() && t.revision <= it->second.trajectory.revision && !it->second.lost) {
    ++counters_.stale;
    return false;
  }
  spline::BSpline curve(t.degree, t.control_points, t.knots);
  const bool same_shape =
      it != peers_.end() && it->second.trajectory.control_points == t.control_points;
  const bool mismatch = !own_digests_.count(t.roadmap_digest);
  Peer peer{t,
            curve,
            same_shape ? it->second.path : conflict::samplePath(spline::withoutKnotShift(curve)),
            std::nullopt,
            mismatch,
            false,
            now_s,
            now_s,
            ClockOffsetEstimator(clock_)};
  if (it != peers_.end()) {
    peer.state = it->second.state;
    peer.clock = it->second.clock;
    peer.state_received_at_s = it->second.state_received_at_s;
    if (it->second.digest_mismatch) peer.mismatch_since_s = it->second.mismatch_since_s;
  }
  peers_.insert_or_assign(t.vehicle, std::move(peer));
  return true;
}

bool PeerTable::offerState(const msg::VehicleState& s, double received_wall_s, std::string& why) {
  ++counters_.states;
  why = msg::validateState(s);
  if (!why.empty()) {
    ++counters_.rejected;
    return false;
  }
  auto it = peers_.find(s.vehicle);
  if (it == peers_.end()) return true;
  Peer& p = it->second;
  p.state = s;
  // Never earlier than before: a state that arrived during this vehicle's own stall must not
  // undo the silence the stall forgave (forgiveSilence moved the mark past the stall).
  p.state_received_at_s = std::max(p.state_received_at_s, received_wall_s);
  p.clock.add(s.sent_wall_s, received_wall_s);
  return true;
}

double PeerTable::freshestState_s() const {
  double freshest_s = 0.0;
  for (const auto& [id, p] : peers_) freshest_s = std::max(freshest_s, p.state_received_at_s);
  return freshest_s;
}

std::vector<VehicleId> PeerTable::silentPeers(double now_s, double silence_s,
                                              double alone_silence_s) const {
  const double freshest_s = freshestState_s();
  std::vector<VehicleId> out;
  for (const auto& [id, p] : peers_) {
    if (p.lost || !p.state || p.state_received_at_s == 0.0) continue;
    if (p.saidFinished()) continue;
    if (freshest_s - p.state_received_at_s > silence_s ||
        now_s - p.state_received_at_s > alone_silence_s) {
      out.push_back(id);
    }
  }
  return out;
}

bool PeerTable::statesStopped(VehicleId id, double silence_s) const {
  const auto it = peers_.find(id);
  if (it == peers_.end() || !it->second.state || it->second.state_received_at_s == 0.0) return true;
  return freshestState_s() - it->second.state_received_at_s >= silence_s;
}

void PeerTable::addOwnDigest(const std::string& digest, double now_s) {
  own_digests_.insert(digest);
  for (auto& [id, peer] : peers_) {
    const bool mismatch = !own_digests_.count(peer.trajectory.roadmap_digest);
    if (mismatch && !peer.digest_mismatch) peer.mismatch_since_s = now_s;
    peer.digest_mismatch = mismatch;
  }
}

void PeerTable::forgiveSilence(double gap_s) {
  for (auto& [id, p] : peers_) {
    if (p.state_received_at_s != 0.0) p.state_received_at_s += gap_s;
  }
}

bool PeerTable::markLost(VehicleId id) {
  auto it = peers_.find(id);
  if (it == peers_.end() || it->second.lost) return false;
  it->second.lost = true;
  return true;
}

}  // namespace swarm::agent
