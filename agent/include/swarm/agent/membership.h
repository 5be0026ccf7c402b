#pragma once
/// Who is a peer: the swarm the scenario names. A sample for an id outside it (or id 0) never
/// makes a peer — it is not waited for, ranked or listed as heard — yet what it reports of its
/// motion is avoided as an uncooperative moving obstacle. Samples a second writer sent for a
/// bound id (agent/sender_binding.h, applied by the transport) and samples whose writer's DDS
/// partition does not bind it to the id (under DDS Security) are counted and logged here.

#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "swarm/agent/log.h"
#include "swarm/agent/transport.h"
#include "swarm/config/kinds.h"
#include "swarm/core/sim_clock.h"
#include "swarm/msg/messages.h"

namespace swarm::agent {

/// Obstacles standing for a stranger's motion carry this bit (with the stranger's id in the low
/// bits), apart from the scenario's obstacle ids.
constexpr std::uint32_t kStrangerObstacleIdBit = 0x40000000u;

/// Options of the membership rule.
struct MembershipOptions {
  /// Closed: only the scenario's vehicles are peers. Open: any id but 0 (docs/security.md).
  config::MembershipMode mode = config::MembershipMode::kClosed;
  /// A stranger's last reported motion is forgotten this long after it was received, wall s.
  double stranger_lifetime_wall_s = 2.0;
  /// Radius of the sphere a stranger is avoided as (the separation owed to a vehicle), metres.
  double stranger_radius_m = 1.0;
  /// Throws std::invalid_argument naming the bad field and value.
  void validate() const;
};

/// Samples screened out since start-up.
struct MembershipCounters {
  std::uint64_t unknown_vehicle = 0;   ///< trajectories and states of non-members
  std::uint64_t duplicate_writer = 0;  ///< samples of a second writer for a bound id
  /// samples from a writer outside the claimed vehicle's partition (DDS Security)
  std::uint64_t partition_mismatch = 0;
};

/// The membership rule of one vehicle (or the monitor). Not thread-safe: owned by its loop.
class Membership {
 public:
  /// `roster`: the scenario's vehicle ids.
  Membership(MembershipOptions options, std::set<VehicleId> roster, LogFn log);

  /// True when samples under `id` may make a peer.
  bool admits(VehicleId id) const;
  /// Removes every non-member's well-formed trajectories and states and its liveliness reports
  /// from `in` and counts them, in.duplicate_writers and in.partition_mismatches; logs each
  /// stranger, each second writer and each writer outside its claimed vehicle's partition once.
  /// A sample failing msg::validate* stays in `in` whatever id it claims: validation comes
  /// first, so the peer table rejects and counts it (as the monitor does).
  /// Returns the strangers' latest valid reported motion as dynamic obstacles observed at
  /// now_wall_s (their position then, velocity on `clock`, lifetime stranger_lifetime_wall_s).
  std::vector<msg::Obstacle> screen(Inbox& in, double now_wall_s, const SimClock& clock);

  const MembershipCounters& counters() const { return counters_; }

 private:
  /// A sphere at p moving at v (simulated m/s), standing for stranger `id`.
  msg::Obstacle obstacleFor(VehicleId id, const Vec3& p, const Vec3& v_mps_sim,
                            double now_wall_s) const;

  MembershipOptions options_;
  std::set<VehicleId> roster_;
  LogFn log_;
  MembershipCounters counters_;
  std::set<VehicleId> strangers_logged_;
  std::set<std::pair<VehicleId, std::string>> duplicates_logged_;
  std::set<std::pair<VehicleId, std::string>> mismatches_logged_;
};

}  // namespace swarm::agent
