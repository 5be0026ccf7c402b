#pragma once
/// The decision logic of one vehicle: plan, negotiate by priority-ID knot rescaling, fly.
/// No middleware here: it talks through agent::Transport and is told the time.

#include <functional>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <utility>

#include "swarm/agent/peer_table.h"
#include "swarm/agent/transport.h"
#include "swarm/config/scenario.h"
#include "swarm/env/obstacle_script.h"
#include "swarm/plan/pipeline.h"
#include "swarm/plan/replan.h"

namespace swarm::agent {

/// Log sink: the runtime passes spdlog, tests collect lines.
using LogFn = std::function<void(const std::string& level, const std::string& line)>;

/// Figures reported on exit.
struct VehicleSummary {
  std::uint32_t revisions = 0;      ///< trajectory revisions published
  double stretch_factor = 1.0;      ///< final knot stretch against the unscaled plan
  double delay_s = 0.0;             ///< final knot shift (hover at the start), simulated s
  double planned_duration_s = 0.0;  ///< unscaled, simulated seconds
  double flown_duration_s = 0.0;    ///< after rescaling, simulated seconds
  double launch_time_s = 0.0;       ///< wall time the flight began
  int relaunches = 0;               ///< launches moved because a conflict was still open
  int rejoins = 0;                  ///< times the transport rejoined for an unheard peer
  std::size_t mismatched_peers = 0;
  int replans = 0;                   ///< in-flight trajectory changes
  std::size_t static_obstacles = 0;  ///< new static obstacles applied to the roadmap
  ReceptionCounters counters;
};

/// One vehicle's life: kPlanning → kNegotiating → kFlying → kArrived (or kFailed).
///
/// Time base without a coordinator: every vehicle proposes a launch at the time its plan is
/// ready plus the negotiation window and adopts any later proposal it hears while its own launch is
/// more than launch_guard_s away; so vehicles started by hand within a window of each other launch
/// together, at the latest proposal. A vehicle that hears of a launch only inside the guard, or
/// after it, launches later in its own group and yields to the earlier group. All launch times
/// are wall-clock UNIX seconds: hosts must run synchronised clocks (NTP/PTP); the simulated clock
/// is wall time × time_scale. Not thread-safe: call step() from one loop.
///
/// In flight (issue 4), every check_period_s and whenever something new is heard, the rest of
/// the trajectory is checked against the predicted dynamic obstacles, the static map (new
/// obstacles update the vehicle's own World: roadmap and digest, as on every vehicle) and the
/// peers it must give way to; a conflict is resolved from a splice replan_delay_s ahead
/// (time scaling first, then a detour, else a stop on the path) and the whole spliced curve is
/// republished. Flying vehicles give way to lower ids, to vehicles that cannot yield (lost,
/// failed, holding) and to obstacles; a new curve is checked against every known trajectory.
class Vehicle {
 public:
  /// `world` is this vehicle's own: new static obstacles are applied to it.
  /// `resume_from`: where the simulated body is when a vehicle process restarts mid-flight
  /// (it plans from there instead of the scenario start).
  Vehicle(const config::Scenario& scenario, VehicleId id, plan::World& world, Transport& transport,
          double boot_time_s, LogFn log, std::optional<Vec3> resume_from = std::nullopt);

  /// One iteration: drain the inbox, re-negotiate if anything changed, advance the flight,
  /// publish what is due. now_s is the wall clock, UNIX seconds.
  void step(double now_s);

  msg::Phase phase() const { return phase_; }
  bool finished() const { return finished_; }
  const std::string& failureReason() const { return failure_; }
  VehicleSummary summary() const;
  /// The trajectory currently published (empty before planning succeeded).
  const std::optional<msg::Trajectory>& published() const { return published_; }
  const PeerTable& peers() const { return peers_; }
  /// Where the simulated body is at wall time now_s (start, on the trajectory, or parked).
  Vec3 bodyPosition(double now_s) const;

 private:
  void plan(double now_s);
  void ingest(double now_s);
  void negotiate(double now_s);
  /// Ranks the swarm and returns the trajectories of the vehicles ranked above this one.
  std::vector<conflict::Obstruction> obstructionsAbove(double now_s, std::size_t* rank,
                                                       std::size_t* ranked);
  void tryLaunch(double now_s);
  void fly(double now_s);
  /// Applies new static obstacles to the world, keeps the latest dynamic observations.
  void ingestObstacles(const std::vector<msg::Obstacle>& obstacles, double now_s);
  /// Sensed mode: the scripted obstacles within sensing range of this vehicle are detected
  /// (their true state now) and published, so peers learn of them too.
  void sense(double now_s);
  /// Predicted dynamic obstacles as obstructions on this vehicle's simulated clock.
  std::vector<conflict::Obstruction> obstacleObstructions(double now_s) const;
  /// Peers a flying vehicle must keep clear of: all (validate) or only those it gives way to.
  std::vector<conflict::Obstruction> peerObstructions(double now_s, bool all) const;
  /// The in-flight check and, on a conflict, the replan.
  void checkFlight(double now_s);
  /// Plans the base trajectory again from the start (a new static obstacle before launch).
  void replanBeforeLaunch(double now_s);
  /// Offset to add to a peer's wall times to read them on this vehicle's clock: its measured
  /// clock offset when beyond kClockToleranceS, else 0 (below it offset and latency look alike).
  double clockCorrection(const Peer& peer) const;
  /// A lost peer (crashed or cut off): its last position and every point of its path it could
  /// have reached since it was last heard of, up to now plus a look-ahead, blocked at all times.
  std::vector<conflict::Obstruction> lostPeerRegion(const Peer& peer, double now_s) const;
  /// The peer's latest state does not list this vehicle: it does not hold this vehicle's
  /// trajectory, so it cannot yield to it (a late or one-way DDS handshake).
  bool deafToMe(const Peer& peer) const;
  /// A scenario vehicle some peer holds the trajectory of but this one does not (or has lost),
  /// with that peer; empty when there is none.
  std::optional<std::pair<VehicleId, VehicleId>> heardOnlyByOthers() const;
  /// Scenario vehicles never heard of: each may be sitting at its scenario start (not started,
  /// or started but not yet discovered), so that point is blocked, at the distrust separation.
  std::vector<conflict::Obstruction> unheardStarts(double now_s) const;
  /// Publishes the current trajectory again as a new revision (same curve and status).
  void republish();
  void setFlight(spline::BSpline curve, std::vector<Vec3> route, std::vector<double> times);
  void publishTrajectory(const spline::BSpline& curve, msg::TrajectoryStatus status);
  void publishStateIfDue(double now_s, const Vec3& p, const Vec3& v, double sim_time_s);
  void fail(const std::string& why, double now_s);
  void announceFailure(double now_s);

  const config::Scenario& scenario_;
  VehicleId id_;
  plan::World& world_;
  Transport& transport_;
  LogFn log_;
  PeerTable peers_;
  msg::Phase phase_ = msg::Phase::kPlanning;
  bool finished_ = false;
  std::string failure_;
  double boot_time_s_;
  double ready_time_s_ = 0.0;  ///< when the plan was ready
  double launch_time_s_;
  std::optional<spline::BSpline> base_;  ///< unscaled plan, knots from 0
  std::optional<conflict::PathSamples> base_path_;
  double path_length_m_ = 0.0;
  conflict::RescaleResult timing_;  ///< knot rescaling against the unscaled plan
  bool resolved_ = false;
  bool above_settled_ = false;  ///< everyone ranked above has committed or cannot yield
  bool dirty_ = true;           ///< knowledge changed since the last negotiation
  std::optional<msg::Trajectory> published_;
  std::uint32_t revision_ = 0;
  double next_state_s_ = 0.0;
  double arrived_at_s_ = 0.0;
  int relaunches_ = 0;
  Vec3 failed_at_ = Vec3::Zero();
  double failed_time_s_ = 0.0;
  /// The trajectory being flown (knots from the launch), its waypoints and their times.
  std::optional<spline::BSpline> flight_;
  std::vector<Vec3> route_;
  std::vector<double> route_times_;
  std::vector<Vec3> base_route_;                    ///< waypoints of the base plan
  std::map<std::uint32_t, msg::Obstacle> dynamic_;  ///< latest observation per obstacle id
  std::set<std::uint32_t> applied_static_;
  std::set<VehicleId> reported_mismatch_;
  bool flight_dirty_ = false;
  double next_check_s_ = 0.0;
  int replans_ = 0;
  plan::ReplanOptions replan_options_;
  env::LaunchEpoch epoch_;  ///< the swarm's launch, the time base of scripted obstacles
  std::map<std::uint32_t, double> sensed_at_s_;  ///< last publication of a sensed obstacle
  std::optional<Vec3> resume_from_;
  std::set<VehicleId> reported_clock_;
  std::set<VehicleId> heard_again_;       ///< lost peers heard again since their loss
  std::set<VehicleId> reported_unheard_;  ///< silent vehicles this one launched without
  bool waiting_to_hear_ = false;          ///< holding until a vehicle its peers hear is heard here
  double waiting_since_s_ = 0.0;          ///< since when (or since the last rejoin)
  int rejoins_ = 0;
  int rejoin_attempts_ = 0;
  /// Since when each peer's states have not listed this vehicle (see kDeafRepublishS).
  std::map<VehicleId, double> deaf_since_s_;
  ///< ///< since the wait began; each doubles the next wait
  double last_step_s_ = 0.0;
};

}  // namespace swarm::agent
