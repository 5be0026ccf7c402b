#include "swarm/agent/peer_obstructions.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <stdexcept>
#include <string>

#include "swarm/core/format.h"

namespace swarm::agent {

namespace {

/// Moves every obstruction of `pieces` to the end of `out`.
void append(std::vector<conflict::Obstruction>& out, std::vector<conflict::Obstruction> pieces) {
  out.insert(out.end(), std::make_move_iterator(pieces.begin()),
             std::make_move_iterator(pieces.end()));
}

}  // namespace

void PeerObstructionOptions::validate() const {
  const auto check = [](double v, const char* name) {
    if (!(v > 0.0) || !std::isfinite(v)) {
      throw std::invalid_argument(std::string("peer obstructions: ") + name +
                                  " must be positive and finite (" + core::fmt(v) + ")");
    }
  };
  check(lost_early_sim_s, "lost_early_sim_s");
  check(lost_sample_spacing_m, "lost_sample_spacing_m");
  check(lost_grace_sim_s, "lost_grace_sim_s");
  check(give_way_wall_s, "give_way_wall_s");
  check(in_flight_tie_sim_s, "in_flight_tie_sim_s");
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
      health_.separationFrom(peer, scenario_.separation_m, topSpeed_m_per_wall_s()));
}

std::vector<conflict::Obstruction> PeerObstructions::lostRegion(const Peer& peer,
                                                                double now_wall_s) const {
  const double corr = health_.clockCorrection_s(peer);
  const double sep = health_.separationFrom(peer, scenario_.separation_m, topSpeed_m_per_wall_s());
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
  // Unheard, it may have stopped or slowed anywhere on its path since it was last heard of, but
  // it is nowhere ahead of its plan: each point binds from when the plan reaches it, so a curve
  // clear of the region now stays clear as time goes on, and whoever flies ahead of it on the
  // same path is not caught by it. Once its trajectory has ended by the grace period it has
  // either arrived (it stays at its goal, the end of its trajectory) or crashed (it stays where
  // it was last heard of): blocking its whole path for ever would leave everyone who must cross
  // it parked.
  if (now_sim_s - start_sim_s > curve.tEnd() + options_.lost_grace_sim_s) return out;
  const double from = std::clamp(last_heard_sim_s - start_sim_s, curve.tBegin(), curve.tEnd());
  const double step =
      options_.lost_sample_spacing_m / std::max(curve.derivativeCurve().hullNormBound(), 1e-3);
  for (double t = from;; t = std::min(t + step, curve.tEnd())) {
    conflict::Obstruction o =
        conflict::makeObstruction(pid, spline::BSpline::constant(curve.eval(t)), now_sim_s, sep);
    o.binds_from_sim_s = start_sim_s + t - options_.lost_early_sim_s;
    out.push_back(std::move(o));
    if (t >= curve.tEnd()) break;
  }
  return out;
}

std::vector<conflict::Obstruction> PeerObstructions::certainAtRest(conflict::Obstruction moving,
                                                                   const Peer& peer) const {
  const double bare = health_.separationFrom(peer, scenario_.separation_m, 0.0);
  if (peer.lost || !(moving.required_m > bare) || !(moving.curve.duration() > 0.0)) {
    return {std::move(moving)};
  }
  const double doubt_sim_s = peer.clock.uncertainty_s() * clock_.scale();
  const conflict::TimedCurve timed = moving.timed();
  const double surely_left_sim_s = timed.beginTime() - doubt_sim_s;
  const double surely_arrived_sim_s = timed.endTime() + doubt_sim_s;
  const double from = moving.binds_from_sim_s;
  const double until = moving.binds_until_sim_s;
  std::vector<conflict::Obstruction> out;
  const auto add = [&](conflict::Obstruction o, double piece_from, double piece_until) {
    o.binds_from_sim_s = std::max(from, piece_from);
    o.binds_until_sim_s = std::min(until, piece_until);
    if (o.binds_from_sim_s <= o.binds_until_sim_s) out.push_back(std::move(o));
  };
  const auto still = [&](double t) {
    return conflict::makeObstruction(moving.id, spline::BSpline::constant(moving.curve.eval(t)),
                                     moving.start_sim_s, bare);
  };
  conflict::Obstruction at_start = still(moving.curve.tBegin());
  conflict::Obstruction at_end = still(moving.curve.tEnd());
  add(std::move(at_start), -std::numeric_limits<double>::infinity(), surely_left_sim_s);
  add(std::move(moving), surely_left_sim_s, surely_arrived_sim_s);
  add(std::move(at_end), surely_arrived_sim_s, std::numeric_limits<double>::infinity());
  return out;
}

std::vector<conflict::Obstruction> PeerObstructions::of(const Peer& peer, double now_wall_s) const {
  std::vector<conflict::Obstruction> out = certainAtRest(trajectoryOf(peer), peer);
  if (peer.lost) {
    append(out, lostRegion(peer, now_wall_s));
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

std::set<VehicleId> PeerObstructions::aheadInFlight(const PeerTable& peers,
                                                    const spline::BSpline& curve,
                                                    const conflict::PathSamples& path,
                                                    double launch_wall_s) const {
  const conflict::TimedCurve mine = conflict::makeTimedCurve(curve, clock_.toSim_s(launch_wall_s));
  std::set<VehicleId> ahead;
  for (const auto& [pid, peer] : peers.peers()) {
    if (peer.trajectory.status != msg::TrajectoryStatus::kCommitted) continue;
    const conflict::Obstruction theirs = trajectoryOf(peer);
    const std::optional<bool> first =
        conflict::passesFirstInFlight(pid, peer.path, theirs.timed(), self_, path, mine,
                                      theirs.required_m, options_.in_flight_tie_sim_s);
    if (first.value_or(pid < self_)) ahead.insert(pid);
  }
  return ahead;
}

std::vector<conflict::Obstruction> PeerObstructions::waiting(const Peer& peer, double now_wall_s,
                                                             Viewer viewer) const {
  std::vector<conflict::Obstruction> out;
  if (peer.trajectory.status != msg::TrajectoryStatus::kNegotiating || peer.lost) return out;
  const double launch_wall_s = peer.trajectory.launch_wall_s + health_.clockCorrection_s(peer);
  conflict::Obstruction traj = trajectoryOf(peer);
  // It stands at its start: there the clock's doubt moves it nowhere.
  conflict::Obstruction start = conflict::makeObstruction(
      peer.trajectory.vehicle, spline::BSpline::constant(traj.curve.eval(traj.curve.tBegin())),
      clock_.toSim_s(now_wall_s), health_.separationFrom(peer, scenario_.separation_m, 0.0));
  if (viewer != Viewer::kFlying) start.binds_until_sim_s = clock_.toSim_s(launch_wall_s);
  out.push_back(std::move(start));
  if (health_.deafToMe(peer)) {
    append(out, certainAtRest(std::move(traj), peer));
  } else if (launching(peer, now_wall_s)) {
    if (viewer != Viewer::kPlanning) {
      traj.binds_until_sim_s =
          clock_.toSim_s(std::max(now_wall_s, launch_wall_s) + options_.give_way_wall_s);
    }
    append(out, certainAtRest(std::move(traj), peer));
  }
  return out;
}

bool PeerObstructions::launching(const Peer& peer, double now_wall_s) const {
  return peer.trajectory.launch_wall_s + health_.clockCorrection_s(peer) <=
         now_wall_s + options_.give_way_wall_s;
}

std::vector<conflict::Obstruction> PeerObstructions::inFlight(
    const PeerTable& peers, double now_wall_s, bool all, const std::set<VehicleId>& ahead) const {
  std::vector<conflict::Obstruction> out;
  for (const auto& [pid, peer] : peers.peers()) {
    if (peer.trajectory.status == msg::TrajectoryStatus::kNegotiating && !peer.lost) {
      append(out, waiting(peer, now_wall_s, Viewer::kFlying));
      continue;
    }
    if (health_.cannotYield(peer) || ahead.count(pid)) {
      append(out, certainAtRest(trajectoryOf(peer), peer));
    } else if (all) {
      // It gives way once it has heard this vehicle's new plan; until then, and where it parks
      // at its end, it binds.
      conflict::Obstruction flying = trajectoryOf(peer);
      conflict::Obstruction parked = flying;
      parked.binds_from_sim_s = flying.timed().endTime();
      flying.binds_until_sim_s = clock_.toSim_s(now_wall_s + options_.give_way_wall_s);
      append(out, certainAtRest(std::move(flying), peer));
      append(out, certainAtRest(std::move(parked), peer));
    }
    if (peer.lost) {
      append(out, lostRegion(peer, now_wall_s));
    }
  }
  append(out, unheardStarts(peers, now_wall_s));
  return out;
}

std::vector<roadmap::KeepOut> PeerObstructions::stillNeeded(const PeerTable& peers,
                                                            double now_wall_s,
                                                            double margin) const {
  std::vector<roadmap::KeepOut> out;
  const double now_sim_s = clock_.toSim_s(now_wall_s);
  for (const auto& [pid, peer] : peers.peers()) {
    const msg::TrajectoryStatus status = peer.trajectory.status;
    if (peer.lost || (status != msg::TrajectoryStatus::kNegotiating &&
                      status != msg::TrajectoryStatus::kCommitted)) {
      continue;
    }
    const conflict::Obstruction o = trajectoryOf(peer);
    const double t_begin = o.curve.tBegin();
    const double t_end = o.curve.tEnd();
    const double from = status == msg::TrajectoryStatus::kNegotiating
                            ? t_begin
                            : t_begin + (now_sim_s - o.start_sim_s);
    const double radius = o.required_m * margin;
    // A trajectory that ends short of the peer's goal (a stop on its path) is not the way it
    // still has to go: from its end on to its goal, where it resumes to, is needed too. Two
    // vehicles of a swap that both stopped at their starts, each on the other's goal, then see
    // that they stand in the other's way and make way.
    const config::VehicleSpec* spec = scenario_.vehicle(pid);
    const Vec3 end = o.curve.eval(t_end);
    if (spec && (end - spec->goal_m).norm() >= radius / 2.0) {
      const int n = static_cast<int>(std::ceil((spec->goal_m - end).norm() / (radius / 2.0)));
      for (int i = 0; i <= n; ++i) out.push_back({end + (spec->goal_m - end) * i / n, radius});
    }
    if (from >= t_end) continue;  // it stands at the end of its trajectory
    const conflict::PathSamples path = conflict::samplePath(o.curve, radius / 2.0);
    const std::size_t n = path.points.size();
    for (std::size_t i = 0; i < n; ++i) {
      const double t =
          n > 1 ? t_begin + (t_end - t_begin) * static_cast<double>(i) / static_cast<double>(n - 1)
                : t_begin;
      if (t >= from - 1e-9 || i + 1 == n) out.push_back({path.points[i], radius});
    }
  }
  return out;
}

}  // namespace swarm::agent
