#pragma once
/// Obstacle tracking: what a vehicle knows of obstacles and how it predicts them. Owns the
/// latest observation of every dynamic obstacle and the set of static obstacles applied to the
/// vehicle's world; in sensed mode it detects the scripted obstacles within range.

#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "swarm/agent/log.h"
#include "swarm/config/scenario.h"
#include "swarm/conflict/negotiation.h"
#include "swarm/core/sim_clock.h"
#include "swarm/msg/messages.h"
#include "swarm/plan/pipeline.h"

namespace swarm::agent {

/// Obstructions that are obstacles carry this bit in their id, so they are never taken for a
/// vehicle.
constexpr std::uint32_t kObstacleIdBit = 0x80000000u;

/// Options of obstacle tracking.
struct ObstacleTrackerOptions {
  /// Longest linear prediction of a dynamic obstacle, simulated seconds: beyond it the obstacle
  /// is assumed to stay where the prediction ends (conservative).
  double prediction_horizon_sim_s = 60.0;
  /// A sensed dynamic obstacle is republished at most this often, wall seconds.
  double sense_period_wall_s = 0.1;
  /// Throws std::invalid_argument naming the bad field and value.
  void validate() const;
};

/// What an ingest changed.
struct ObstacleUpdate {
  bool changed = false;  ///< a dynamic observation or the static map changed
  /// The world's digest after each static obstacle applied, in order (empty: world unchanged).
  std::vector<std::string> digests;
};

/// The vehicle's obstacle knowledge. Not thread-safe: owned by the vehicle loop.
class ObstacleTracker {
 public:
  ObstacleTracker(ObstacleTrackerOptions options, LogFn log);

  /// Validates the messages, keeps the newest observation of each dynamic obstacle and applies
  /// each new static obstacle once to `world` (never removed, even when withdrawn: the roadmap
  /// update is monotone, so every vehicle ends with the same roadmap in any order).
  ObstacleUpdate ingest(const std::vector<msg::Obstacle>& obstacles, plan::World& world);
  /// Sensed mode: the scripted obstacles within range_m of `here` at now (their true state,
  /// played from the swarm's launch epoch), each at most once per sense period (static ones
  /// once); returns the observations, which the caller publishes and ingests.
  std::vector<msg::Obstacle> sense(const config::Scenario& scenario, double now_wall_s,
                                   const Vec3& here, std::optional<double> epoch_wall_s);
  /// Predicted dynamic obstacles as obstructions on the simulated clock: linear extrapolation
  /// of the last observation until it leaves `bounds` (plus its size), its lifetime ends or the
  /// horizon ends, at its bounding radius + d_safe_m.
  std::vector<conflict::Obstruction> obstructions(double now_wall_s, const SimClock& clock,
                                                  const Bounds& bounds, double d_safe_m) const;
  /// Static obstacles applied so far.
  std::size_t staticApplied() const { return applied_static_.size(); }

 private:
  ObstacleTrackerOptions options_;
  LogFn log_;
  std::map<std::uint32_t, msg::Obstacle> dynamic_;  ///< latest observation per obstacle id
  std::set<std::uint32_t> applied_static_;
  std::map<std::uint32_t, double> sensed_at_wall_s_;  ///< last publication of a sensed obstacle
};

}  // namespace swarm::agent
