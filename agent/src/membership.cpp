#include "swarm/agent/membership.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "swarm/core/format.h"
#include "swarm/msg/validate.h"
#include "swarm/spline/bspline.h"

namespace swarm::agent {
namespace {

/// Keeps the elements of `items` that `keep` accepts, and the same elements of each parallel
/// vector (one that is not index for index with `items` is left as it is).
template <typename T, typename Keep, typename... Parallel>
void keepIf(std::vector<T>& items, Keep keep, std::vector<Parallel>&... parallel) {
  const std::size_t n = items.size();
  [[maybe_unused]] const auto moveDown = [n](auto& v, std::size_t to, std::size_t from) {
    if (v.size() == n) v[to] = std::move(v[from]);
  };
  [[maybe_unused]] const auto cut = [n](auto& v, std::size_t size) {
    if (v.size() == n) v.resize(size);
  };
  std::size_t out = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!keep(items[i])) continue;
    if (out != i) {
      items[out] = std::move(items[i]);
      (moveDown(parallel, out, i), ...);
    }
    ++out;
  }
  (cut(parallel, out), ...);
  items.resize(out);
}

}  // namespace

void MembershipOptions::validate() const {
  if (!(stranger_lifetime_wall_s > 0.0) || !std::isfinite(stranger_lifetime_wall_s)) {
    throw std::invalid_argument("membership.stranger_lifetime_wall_s must be positive (" +
                                core::fmt(stranger_lifetime_wall_s) + ")");
  }
  if (!(stranger_radius_m > 0.0) || !std::isfinite(stranger_radius_m)) {
    throw std::invalid_argument("membership.stranger_radius_m must be positive (" +
                                core::fmt(stranger_radius_m) + ")");
  }
}

Membership::Membership(MembershipOptions options, std::set<VehicleId> roster, LogFn log)
    : options_(options), roster_(std::move(roster)), log_(std::move(log)) {
  options_.validate();
}

bool Membership::admits(VehicleId id) const {
  if (id.value() == 0) return false;
  return options_.mode == config::MembershipMode::kOpen || roster_.count(id) > 0;
}

msg::Obstacle Membership::obstacleFor(VehicleId id, const Vec3& p, const Vec3& v_mps_sim,
                                      double now_wall_s) const {
  msg::Obstacle o;
  o.id = kStrangerObstacleIdBit | (id.value() & (kStrangerObstacleIdBit - 1));
  o.kind = msg::ObstacleKind::kDynamic;
  o.shape = msg::ObstacleShape::kSphere;
  o.position_m = p;
  o.size_m =
      Vec3(options_.stranger_radius_m, options_.stranger_radius_m, options_.stranger_radius_m);
  o.velocity_mps = v_mps_sim;
  o.observed_wall_s = now_wall_s;
  o.lifetime_wall_s = options_.stranger_lifetime_wall_s;
  return o;
}

std::vector<msg::Obstacle> Membership::screen(Inbox& in, double now_wall_s, const SimClock& clock) {
  for (const DuplicateWriterSample& d : in.duplicate_writers) {
    ++counters_.duplicate_writer;
    if (duplicates_logged_.insert({d.vehicle, d.sender}).second && log_) {
      log_("warn", "two writers claim vehicle " + std::to_string(d.vehicle.value()) + ": " +
                       d.kind + " from " + d.sender + " ignored, the id is bound to " +
                       d.bound_sender);
    }
  }
  for (const PartitionMismatchSample& m : in.partition_mismatches) {
    ++counters_.partition_mismatch;
    if (mismatches_logged_.insert({m.vehicle, m.sender}).second && log_) {
      log_("warn", m.kind + " for vehicle " + std::to_string(m.vehicle.value()) + " from " +
                       m.sender + " ignored (partition mismatch): its writer's partition is " +
                       m.sender_partition + ", not vehicle " + std::to_string(m.vehicle.value()) +
                       "'s own");
    }
  }
  std::map<VehicleId, msg::Obstacle> seen;
  const auto stranger = [&](VehicleId id, const char* kind) {
    ++counters_.unknown_vehicle;
    if (strangers_logged_.insert(id).second && log_) {
      log_("warn", std::string(kind) + " from vehicle " + std::to_string(id.value()) +
                       ", not a member of this swarm: never a peer, its motion avoided as an "
                       "obstacle");
    }
  };
  // Validation comes first, as in the monitor: a malformed sample stays in the inbox for the
  // peer table to reject and count whatever id it claims; only a well-formed one is a
  // stranger's. Samples arrive in order, so each stranger's last valid one sets its obstacle.
  const auto keepTrajectory = [&](const msg::Trajectory& t) {
    if (admits(t.vehicle)) return true;
    if (!msg::validateTrajectory(t, now_wall_s).empty()) return true;
    stranger(t.vehicle, "trajectory");
    const spline::BSpline curve(t.degree, t.control_points, t.knots);
    const double tau = std::clamp(curve.tBegin() + (now_wall_s - t.start_wall_s) * t.time_scale,
                                  curve.tBegin(), curve.tEnd());
    const bool moving = tau > curve.tBegin() && tau < curve.tEnd();
    // Its knots run on its simulated clock; the obstacle's velocity is on this one's.
    const Vec3 v = moving ? Vec3(curve.derivative(tau, 1) * (t.time_scale / clock.scale()))
                          : Vec3(Vec3::Zero());
    seen.insert_or_assign(t.vehicle, obstacleFor(t.vehicle, curve.eval(tau), v, now_wall_s));
    return false;
  };
  keepIf(in.trajectories, keepTrajectory, in.trajectory_writers);
  const auto keepState = [&](const msg::VehicleState& s) {
    if (admits(s.vehicle)) return true;
    if (!msg::validateState(s).empty()) return true;
    stranger(s.vehicle, "state");
    seen.insert_or_assign(
        s.vehicle, obstacleFor(s.vehicle, s.position_m, clock.toWall_s(1.0) * s.velocity_mps_wall,
                               now_wall_s));
    return false;
  };
  keepIf(in.states, keepState, in.state_writers, in.state_ages_wall_s);
  for (std::vector<VehicleId>* ids : {&in.lost_vehicles, &in.recovered_vehicles}) {
    keepIf(*ids, [&](VehicleId id) { return admits(id); });
  }
  std::vector<msg::Obstacle> out;
  for (auto& [id, o] : seen) {
    if (msg::validateObstacle(o).empty()) out.push_back(std::move(o));
  }
  return out;
}

}  // namespace swarm::agent
