#include "swarm/agent/obstacle_tracker.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "swarm/core/format.h"
#include "swarm/env/obstacle_model.h"
#include "swarm/env/obstacle_script.h"
#include "swarm/msg/validate.h"

namespace swarm::agent {

void ObstacleTrackerOptions::validate() const {
  if (!(prediction_horizon_sim_s > 0.0) || !std::isfinite(prediction_horizon_sim_s)) {
    throw std::invalid_argument("obstacles.prediction_horizon_sim_s must be positive (" +
                                core::fmt(prediction_horizon_sim_s) + ")");
  }
  if (!(sense_period_wall_s > 0.0) || !std::isfinite(sense_period_wall_s)) {
    throw std::invalid_argument("obstacles.sense_period_wall_s must be positive (" +
                                core::fmt(sense_period_wall_s) + ")");
  }
}

ObstacleTracker::ObstacleTracker(ObstacleTrackerOptions options, LogFn log)
    : options_(options), log_(std::move(log)) {
  options_.validate();
}

ObstacleUpdate ObstacleTracker::ingest(const std::vector<msg::Obstacle>& obstacles,
                                       plan::World& world) {
  ObstacleUpdate u;
  for (const msg::Obstacle& o : obstacles) {
    if (const std::string why = msg::validateObstacle(o); !why.empty()) {
      log_("warn", "dropped obstacle " + std::to_string(o.id) + ": " + why);
      continue;
    }
    if (o.kind == msg::ObstacleKind::kDynamic) {
      auto it = dynamic_.find(o.id);
      if (it != dynamic_.end() && it->second.observed_wall_s >= o.observed_wall_s) continue;
      if (it == dynamic_.end() && !o.withdrawn) {
        log_("info", "dynamic obstacle " + std::to_string(o.id) + " seen at (" +
                         core::fmt(o.position_m.x()) + ", " + core::fmt(o.position_m.y()) + ", " +
                         core::fmt(o.position_m.z()) + ")");
      }
      dynamic_[o.id] = o;
      u.changed = true;
      continue;
    }
    if (o.withdrawn || !applied_static_.insert(o.id).second) continue;
    world.applyStaticObstacle(env::shapeAt(o, o.position_m));
    u.changed = true;
    u.digests.push_back(world.digest());
    log_("info", "static obstacle " + std::to_string(o.id) + " applied: roadmap digest now " +
                     world.digest());
  }
  return u;
}

std::vector<msg::Obstacle> ObstacleTracker::sense(const config::Scenario& scenario,
                                                  double now_wall_s, const Vec3& here,
                                                  std::optional<double> epoch_wall_s) {
  std::vector<msg::Obstacle> seen;
  if (!epoch_wall_s) return seen;
  const double ts = scenario.runtime.time_scale;
  for (const config::ScriptedObstacle& o : scenario.scripted_obstacles) {
    const std::optional<msg::Obstacle> m = env::observe(o, *epoch_wall_s, now_wall_s, ts);
    if (!m || m->withdrawn) continue;
    if (env::distanceAt(*m, here, now_wall_s, ts) > scenario.sensing.range_m) continue;
    auto it = sensed_at_wall_s_.find(o.id);
    const bool due = it == sensed_at_wall_s_.end() ||
                     (o.dynamic && now_wall_s - it->second >= options_.sense_period_wall_s);
    if (!due) continue;
    if (it == sensed_at_wall_s_.end()) {
      log_("info", "sensed obstacle " + std::to_string(o.id) + " within " +
                       core::fmt(scenario.sensing.range_m) + " m");
    }
    sensed_at_wall_s_[o.id] = now_wall_s;
    seen.push_back(*m);
  }
  return seen;
}

std::vector<conflict::Obstruction> ObstacleTracker::obstructions(double now_wall_s,
                                                                 const SimClock& clock,
                                                                 const Bounds& bounds,
                                                                 double d_safe_m) const {
  std::vector<conflict::Obstruction> out;
  for (const auto& [oid, o] : dynamic_) {
    if (o.withdrawn) continue;
    if (o.lifetime_wall_s > 0.0 && now_wall_s > o.observed_wall_s + o.lifetime_wall_s) continue;
    const Vec3 p0 = env::boundingCentre(o, env::predictedPosition(o, now_wall_s, clock.scale()));
    const double r = env::boundingRadius(o);
    // Predict until it has left the world (plus its size) or the horizon ends.
    double horizon_sim_s = options_.prediction_horizon_sim_s;
    for (int d = 0; d < 3; ++d) {
      const double v = o.velocity_mps[d];
      if (v > 0.0) horizon_sim_s = std::min(horizon_sim_s, (bounds.max_m[d] + r - p0[d]) / v);
      if (v < 0.0) horizon_sim_s = std::min(horizon_sim_s, (bounds.min_m[d] - r - p0[d]) / v);
    }
    horizon_sim_s = std::max(horizon_sim_s, 1e-3);
    if (o.lifetime_wall_s > 0.0) {
      horizon_sim_s = std::min(
          horizon_sim_s,
          std::max(1e-3, clock.elapsedSim_s(now_wall_s, o.observed_wall_s + o.lifetime_wall_s)));
    }
    spline::BSpline line(1, {p0, Vec3(p0 + o.velocity_mps * horizon_sim_s)},
                         {0, 0, horizon_sim_s, horizon_sim_s});
    out.push_back(conflict::makeObstruction(VehicleId(kObstacleIdBit | oid), std::move(line),
                                            clock.toSim_s(now_wall_s), r + d_safe_m));
  }
  return out;
}

}  // namespace swarm::agent
