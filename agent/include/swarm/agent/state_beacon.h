#pragma once
/// The heartbeat: a vehicle's state announced at the state rate from what its loop last said,
/// so a loop busy planning or negotiating (seconds, on a loaded machine) is never taken for a
/// lost vehicle by its peers. The body's motion is a function of wall time alone (standing at a
/// point, or flying a committed curve from its launch), so announcing it needs nothing the loop
/// is computing. Peers read states as the heartbeat (peer_health.h): what it measures is that the
/// process and its middleware are alive, not how long a plan takes.

#include <mutex>
#include <optional>
#include <vector>

#include "swarm/agent/transport.h"
#include "swarm/core/sim_clock.h"
#include "swarm/msg/messages.h"
#include "swarm/spline/bspline.h"

namespace swarm::agent {

/// Where a body flying `curve` (knots in simulated seconds from its launch) is after
/// t_sim simulated seconds: at the curve's end once it has ended.
Vec3 bodyOnCurve(const spline::BSpline& curve, double t_sim);
/// The body's velocity there, metres per wall second (what a state reports).
Vec3 bodyVelocityOnCurve_mps_wall(const spline::BSpline& curve, double t_sim,
                                  const SimClock& clock);

/// What the loop tells the beacon; everything but the motion is copied into each state.
struct BeaconFacts {
  msg::Phase phase = msg::Phase::kNegotiating;
  std::uint32_t revision = 0;    ///< the published trajectory's revision
  std::vector<VehicleId> heard;  ///< peers heard, sorted (health's heard list)
};

/// Publishes one vehicle's state at most every 1/rate_hz wall seconds. Thread-safe: the loop
/// updates it and ticks it after each step; the process's heartbeat thread ticks it too.
class StateBeacon {
 public:
  /// Throws std::invalid_argument for a rate that is not positive and finite.
  StateBeacon(Transport& transport, VehicleId id, double rate_hz, SimClock clock);

  /// The body stands at p (waiting at its start, held, failed).
  void standAt(const Vec3& p, const BeaconFacts& facts);
  /// The body flies `curve` from launch_wall_s and rests at its end afterwards (an arrived
  /// vehicle, facts.phase kArrived, reports zero velocity there).
  void fly(const spline::BSpline& curve, double launch_wall_s, const BeaconFacts& facts);
  /// New facts, same motion.
  void update(const BeaconFacts& facts);
  /// The next tick publishes, whenever it comes (a phase change is announced at once).
  void announceNow();
  /// Publishes the state at now_wall_s if one is due and the beacon has been told a motion.
  /// With `late_wall_s`, only if it has been due for that long: the heartbeat thread fills in
  /// only while the loop is stalled, so a loop that keeps up publishes every state itself.
  void tick(double now_wall_s, double late_wall_s = 0.0);

 private:
  Transport& transport_;
  VehicleId id_;
  double period_wall_s_;
  SimClock clock_;
  std::mutex mutex_;
  bool told_ = false;
  Vec3 standing_ = Vec3::Zero();
  std::optional<spline::BSpline> curve_;
  double launch_wall_s_ = 0.0;
  BeaconFacts facts_;
  double next_wall_s_ = 0.0;
};

}  // namespace swarm::agent
