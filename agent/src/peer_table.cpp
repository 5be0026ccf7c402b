#include "swarm/agent/peer_table.h"

#include "swarm/msg/validate.h"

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
            same_shape ? it->second.path : conflict::samplePath(curve),
            std::nullopt,
            mismatch,
            false,
            now_s,
            now_s};
  if (it != peers_.end()) {
    peer.state = it->second.state;
    if (it->second.digest_mismatch) peer.mismatch_since_s = it->second.mismatch_since_s;
  }
  peers_.insert_or_assign(t.vehicle, std::move(peer));
  return true;
}

bool PeerTable::offerState(const msg::VehicleState& s, std::string& why) {
  ++counters_.states;
  why = msg::validateState(s);
  if (!why.empty()) {
    ++counters_.rejected;
    return false;
  }
  auto it = peers_.find(s.vehicle);
  if (it != peers_.end()) it->second.state = s;
  return true;
}

void PeerTable::addOwnDigest(const std::string& digest, double now_s) {
  own_digests_.insert(digest);
  for (auto& [id, peer] : peers_) {
    const bool mismatch = !own_digests_.count(peer.trajectory.roadmap_digest);
    if (mismatch && !peer.digest_mismatch) peer.mismatch_since_s = now_s;
    peer.digest_mismatch = mismatch;
  }
}

bool PeerTable::markLost(VehicleId id) {
  auto it = peers_.find(id);
  if (it == peers_.end() || it->second.lost) return false;
  it->second.lost = true;
  return true;
}

}  // namespace swarm::agent
