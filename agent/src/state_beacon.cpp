#include "swarm/agent/state_beacon.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "swarm/core/format.h"

namespace swarm::agent {

Vec3 bodyOnCurve(const spline::BSpline& curve, double t_sim) {
  return curve.eval(std::min(t_sim, curve.tEnd()));
}

Vec3 bodyVelocityOnCurve_mps_wall(const spline::BSpline& curve, double t_sim,
                                  const SimClock& clock) {
  return curve.derivative(std::min(t_sim, curve.tEnd()), 1) * clock.scale();
}

StateBeacon::StateBeacon(Transport& transport, VehicleId id, double rate_hz, SimClock clock)
    : transport_(transport), id_(id), period_wall_s_(1.0 / rate_hz), clock_(clock) {
  if (!(rate_hz > 0.0) || !std::isfinite(rate_hz)) {
    throw std::invalid_argument("state beacon: rate_hz must be positive and finite (" +
                                core::fmt(rate_hz) + ")");
  }
}

void StateBeacon::standAt(const Vec3& p, const BeaconFacts& facts) {
  const std::lock_guard<std::mutex> lock(mutex_);
  if (facts.phase != facts_.phase) next_wall_s_ = 0.0;
  told_ = true;
  standing_ = p;
  curve_.reset();
  facts_ = facts;
}

void StateBeacon::fly(const spline::BSpline& curve, double launch_wall_s,
                      const BeaconFacts& facts) {
  const std::lock_guard<std::mutex> lock(mutex_);
  if (facts.phase != facts_.phase) next_wall_s_ = 0.0;
  told_ = true;
  curve_ = curve;
  launch_wall_s_ = launch_wall_s;
  facts_ = facts;
}

void StateBeacon::update(const BeaconFacts& facts) {
  const std::lock_guard<std::mutex> lock(mutex_);
  if (facts.phase != facts_.phase) next_wall_s_ = 0.0;
  facts_ = facts;
}

void StateBeacon::announceNow() {
  const std::lock_guard<std::mutex> lock(mutex_);
  next_wall_s_ = 0.0;
}

void StateBeacon::tick(double now_wall_s, double late_wall_s) {
  const std::lock_guard<std::mutex> lock(mutex_);
  if (!told_ || now_wall_s < next_wall_s_ + late_wall_s) return;
  next_wall_s_ = now_wall_s + period_wall_s_;
  msg::VehicleState s;
  s.vehicle = id_;
  s.sent_wall_s = now_wall_s;
  s.phase = facts_.phase;
  s.revision = facts_.revision;
  s.heard = facts_.heard;
  if (curve_) {
    const double t = clock_.elapsedSim_s(launch_wall_s_, now_wall_s);
    s.flight_sim_s = std::min(t, curve_->tEnd());
    s.position_m = bodyOnCurve(*curve_, t);
    s.velocity_mps_wall = facts_.phase == msg::Phase::kArrived
                              ? Vec3::Zero()
                              : bodyVelocityOnCurve_mps_wall(*curve_, t, clock_);
  } else {
    s.flight_sim_s = 0.0;
    s.position_m = standing_;
    s.velocity_mps_wall = Vec3::Zero();
  }
  transport_.publishState(s);
}

}  // namespace swarm::agent
