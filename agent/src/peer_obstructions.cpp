#include "swarm/agent/peer_obstructions.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "swarm/core/format.h"

namespace swarm::agent {

void PeerObstructionOptions::validate() const {
  const auto check = [](double v, const char* name) {
    if (!(v > 0.0) || !std::isfinite(v)) {
      throw std::invalid_argument(std::string("peer obstructions: ") + name +
                                  " must be positive and finite (" + core::fmt(v) + ")");
    }
  };
  check(lost_lookahead_sim_s, "lost_lookahead_sim_s");
  check(lost_sample_spacing_m, "lost_sample_spacing_m");
  check(lost_grace_sim_s, "lost_grace_sim_s");
}

PeerObstructions::PeerObstructions(PeerObstructionOptions options, const config::Scenario& scenario,
                                   const PeerHealth& health, VehicleId self)
    : options_(options),
      scenario_(scenario),
      health_(health),
      self_(self),
      clock_(scenario.runtime.time_scale) {
  options_.validate();
}

conflict::Obstruction PeerObstructions::trajectoryOf(const Peer& peer) const {
  // On this vehicle's simulated clock, whatever time scale the peer runs.
  const double to_mine = clock_.scale() / peer.trajectory.time_scale;
  const double start_wall_s = peer.trajectory.start_wall_s + health_.clockCorrection_s(peer);
  return conflict::makeObstruction(
      peer.trajectory.vehicle, peer.curve.scaledInTime(peer.curve.tBegin(), to_mine),
      clock_.toSim_s(start_wall_s),
      health_.separationFrom(peer, scenario_.separation_m, scenario_.limits.v_max_mps));
}

std::vector<conflict::Obstruction> PeerObstructions::lostRegion(const Peer& peer,
                                                                double now_wall_s) const {
  const double corr = health_.clockCorrection_s(peer);
  const double sep =
      health_.separationFrom(peer, scenario_.separation_m, scenario_.limits.v_max_mps);
  const VehicleId pid = peer.trajectory.vehicle;
  const spline::BSpline curve =
      peer.curve.scaledInTime(peer.curve.tBegin(), clock_.scale() / peer.trajectory.time_scale);
  const double start_sim_s = clock_.toSim_s(peer.trajectory.start_wall_s + corr);
  const double now_sim_s = clock_.toSim_s(now_wall_s);
  const double last_heard_sim_s =
      peer.state ? clock_.toSim_s(peer.state->sent_wall_s + corr) : now_sim_s;
  std::vector<conflict::Obstruction> out;
  if (peer.state) {
    out.push_back(conflict::makeObstruction(pid, spline::BSpline::constant(peer.state->position_m),
                                            now_sim_s, sep));
  }
  // Unheard, it may have stopped or slowed anywhere on its path since it was last heard of. Once
  // its trajectory has ended by the grace period it has either arrived (it stays at its goal,
  // the end of its trajectory) or crashed (it stays where it was last heard of): blocking its
  // whole path for ever would leave everyone who must cross it parked.
  if (now_sim_s - start_sim_s > curve.tEnd() + options_.lost_grace_sim_s) return out;
  const double from = std::clamp(last_heard_sim_s - start_sim_s, curve.tBegin(), curve.tEnd());
  const double to =
      std::clamp(now_sim_s + options_.lost_lookahead_sim_s - start_sim_s, from, curve.tEnd());
  const double step =
      options_.lost_sample_spacing_m / std::max(curve.derivativeCurve().hullNormBound(), 1e-3);
  for (double t = from; t <= to; t += step) {
    out.push_back(
        conflict::makeObstruction(pid, spline::BSpline::constant(curve.eval(t)), now_sim_s, sep));
  }
  return out;
}

std::vector<conflict::Obstruction> PeerObstructions::of(const Peer& peer, double now_wall_s) const {
  std::vector<conflict::Obstruction> out{trajectoryOf(peer)};
  if (peer.lost) {
    for (conflict::Obstruction& o : lostRegion(peer, now_wall_s)) out.push_back(std::move(o));
  }
  return out;
}

std::vector<conflict::Obstruction> PeerObstructions::unheardStarts(const PeerTable& peers,
                                                                   double now_wall_s) const {
  const double sep = scenario_.separation_m * health_.options().distrust_separation_factor;
  std::vector<conflict::Obstruction> out;
  for (VehicleId v : health_.neverHeard(peers)) {
    out.push_back(
        conflict::makeObstruction(v, spline::BSpline::constant(scenario_.vehicle(v)->start_m),
                                  clock_.toSim_s(now_wall_s), sep));
  }
  return out;
}

std::vector<conflict::Obstruction> PeerObstructions::inFlight(const PeerTable& peers,
                                                              double now_wall_s, bool all) const {
  std::vector<conflict::Obstruction> out;
  for (const auto& [pid, peer] : peers.peers()) {
    if (peer.trajectory.status == msg::TrajectoryStatus::kNegotiating && !peer.lost) {
      // Waiting at its start until it launches, and it will give way to flying vehicles — unless
      // it cannot hear this one: then it may fly what it published, at its launch time.
      conflict::Obstruction traj = trajectoryOf(peer);
      out.push_back(conflict::makeObstruction(
          pid, spline::BSpline::constant(traj.curve.eval(traj.curve.tBegin())),
          clock_.toSim_s(now_wall_s), traj.required_m));
      if (health_.deafToMe(peer)) out.push_back(std::move(traj));
      continue;
    }
    if (health_.cannotYield(peer) || all || pid < self_) {
      out.push_back(trajectoryOf(peer));
    }
    if (peer.lost) {
      for (conflict::Obstruction& o : lostRegion(peer, now_wall_s)) out.push_back(std::move(o));
    }
  }
  for (conflict::Obstruction& o : unheardStarts(peers, now_wall_s)) out.push_back(std::move(o));
  return out;
}

}  // namespace swarm::agent
