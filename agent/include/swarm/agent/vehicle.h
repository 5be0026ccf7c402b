#pragma once
/// One vehicle: the phase state machine that composes its parts. No middleware here: it talks
/// through agent::Transport and is told the time.
///
/// The parts, each owning one thing:
/// - Membership: who may be a peer (the scenario's swarm); strangers become obstacles;
/// - PeerTable: the latest valid trajectory and state of every peer;
/// - PeerHealth: who is lost, deaf to this vehicle or clock-shifted (shared rules with the
///   monitor: clock_offset.h, rejoin_policy.h);
/// - PeerObstructions: how peers appear as obstructions on this vehicle's simulated clock;
/// - Negotiator: the base plan and its knot rescaling against the vehicles ranked above;
/// - LaunchAgreement: when to launch, wait, hold or relaunch;
/// - ObstacleTracker: dynamic obstacles, static map updates, sensing;
/// - FlightSupervisor: the flown trajectory, its in-flight checks and replans;
/// - StateBeacon: the heartbeat, announcing where the body is at the state rate.
/// The Vehicle moves through kPlanning → kNegotiating → kFlying → kArrived (or kFailed), feeds
/// each part what arrived and publishes what they decide.

#include <optional>
#include <set>
#include <string>

#include "swarm/agent/flight_supervisor.h"
#include "swarm/agent/launch_agreement.h"
#include "swarm/agent/log.h"
#include "swarm/agent/membership.h"
#include "swarm/agent/negotiator.h"
#include "swarm/agent/obstacle_tracker.h"
#include "swarm/agent/peer_health.h"
#include "swarm/agent/peer_obstructions.h"
#include "swarm/agent/peer_table.h"
#include "swarm/agent/state_beacon.h"
#include "swarm/agent/transport.h"
#include "swarm/config/scenario.h"
#include "swarm/core/sim_clock.h"
#include "swarm/env/obstacle_script.h"
#include "swarm/plan/pipeline.h"

namespace swarm::agent {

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
  int replans = 0;   ///< in-flight trajectory changes
  int reroutes = 0;  ///< new paths before launch: around what stands still, or detours
  std::size_t static_obstacles = 0;  ///< new static obstacles applied to the roadmap
  ReceptionCounters counters;
  MembershipCounters membership;  ///< strangers' and second writers' samples screened out
};

/// Options of every part of a vehicle, from the scenario in one place.
struct VehicleOptions {
  MembershipOptions membership;
  PeerHealthOptions health;
  PeerObstructionOptions obstructions;
  NegotiatorOptions negotiation;
  LaunchOptions launch;
  ObstacleTrackerOptions obstacles;
  FlightOptions flight;
  /// How long an arrived or failed vehicle keeps announcing its final state before it exits,
  /// wall seconds.
  double final_announce_wall_s = 1.0;
  /// The scenario's runtime section mapped onto the parts' options.
  static VehicleOptions fromScenario(const config::Scenario& scenario);
  /// Throws std::invalid_argument naming the bad field and value.
  void validate() const;
};

/// One vehicle's life. Not thread-safe: call step() from one loop; only heartbeat() may be
/// called from another thread.
class Vehicle {
 public:
  /// `world` is this vehicle's own: new static obstacles are applied to it.
  /// `resume_from`: where the simulated body is when a vehicle process restarts mid-flight
  /// (it plans from there instead of the scenario start).
  /// `wall_now`: the process's clock, read mid-step by the flight's checks (FlightSupervisor).
  Vehicle(const config::Scenario& scenario, VehicleId id, plan::World& world, Transport& transport,
          double boot_time_s, LogFn log, std::optional<Vec3> resume_from = std::nullopt,
          WallClock wall_now = {});

  /// One iteration: drain the inbox, re-negotiate if anything changed, advance the flight,
  /// publish what is due. now_s is the wall clock, UNIX seconds.
  void step(double now_s);
  /// Announces the body's state if one has been due for late_s, whatever step() is doing: the
  /// process calls it from a heartbeat thread so a long plan never silences the vehicle, while
  /// a loop that keeps up publishes every state itself. Thread-safe.
  void heartbeat(double now_s, double late_s) { beacon_.tick(now_s, late_s); }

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
  void plan(double now_wall_s);
  void ingest(double now_wall_s);
  void negotiate(double now_wall_s);
  void decideLaunch(double now_wall_s);
  void fly(double now_wall_s);
  /// Applies obstacle messages; a world change before launch may force a new base plan.
  void applyObstacles(const std::vector<msg::Obstacle>& obstacles, double now_wall_s);
  /// Where no timing resolves the conflicts: a new path around what stands still for ever near
  /// this one's (parked, holding, failed, lost or unheard vehicles), adopted only if it
  /// resolves them. True when adopted.
  bool reroute(const std::vector<conflict::Obstruction>& higher, double launch_sim_s);
  /// Where timing resolves but waits long for a vehicle above: a new path around that
  /// vehicle's path, adopted only if it arrives clearly earlier (Negotiator::adoptIfEarlier).
  /// True when adopted.
  bool detour(const std::vector<conflict::Obstruction>& higher, double launch_sim_s);
  /// Plan options with the regions this vehicle keeps out of.
  plan::PlanOptions planOptions() const;
  /// In flight: plan options with only the blockers' paths kept out of. Where others stood at
  /// the last negotiation walled a resume in (swarm64: vehicle 9, parked at its start, found no
  /// route around 2537 regions of vehicles lost for a moment before its launch); the flight
  /// checks see where they stand now (FlightThreats::standing).
  plan::PlanOptions flightPlanOptions() const;
  /// The scenario's via points still ahead: all of them, or after resuming from the body, those
  /// after the route segment nearest to it.
  std::vector<Vec3> viaAhead() const;
  /// This vehicle's plan from start() to its goal (through viaAhead()) with these options.
  plan::VehiclePlan planRoute(const plan::PlanOptions& options) const;
  /// A rescaled curve may be flown: within the limits and clear of static obstacles.
  bool admissible(const spline::BSpline& curve) const;
  /// The start the vehicle plans and waits at.
  Vec3 start() const;
  /// Publishes the current trajectory again as a new revision (same curve and status).
  void republish();
  /// Publishes a stationary trajectory at the start with status kHolding.
  void publishHolding();
  /// Logs, once per vehicle named, that the launch waits for `above` (still negotiating) once
  /// the wait has lasted kLongWaitForAbove_wall_s: a launch put off that long is worth knowing
  /// why (swarm64: a vehicle never launched and its log said nothing for nine minutes).
  void logWaitingFor(std::optional<VehicleId> above, double now_wall_s);
  static constexpr double kLongWaitForAbove_wall_s = 10.0;
  /// What keeps the launch at launch_wall_s from being resolved, for the relaunch's log line: the
  /// frozen trajectory's first conflict, or the vehicle timing could not pass.
  std::string openConflict(double launch_wall_s) const;
  void publishTrajectory(const spline::BSpline& curve, msg::TrajectoryStatus status);
  /// Tells the beacon the phase, the body's motion and the facts a state carries.
  void syncBeacon();
  /// Logs a dropped sample once per (what, sender, reason), for at most kDropsLogged of them:
  /// a malformed stream at 20 Hz is counted, not written to the log 20 times a second.
  void logDrop(const std::string& what, const std::string& why);
  void fail(const std::string& why, double now_wall_s);

  const config::Scenario& scenario_;
  VehicleId id_;
  plan::World& world_;
  Transport& transport_;
  LogFn log_;
  VehicleOptions options_;
  SimClock clock_;
  double boot_wall_s_;
  std::optional<Vec3> resume_from_;

  Membership membership_;
  PeerTable peers_;
  PeerHealth health_;
  PeerObstructions view_;
  Negotiator negotiator_;
  LaunchAgreement launch_;
  ObstacleTracker obstacles_;
  FlightSupervisor flight_;
  StateBeacon beacon_;
  env::LaunchEpoch epoch_;  ///< the swarm's launch, the time base of scripted obstacles

  msg::Phase phase_ = msg::Phase::kPlanning;
  bool finished_ = false;
  std::string failure_;
  bool negotiation_dirty_ = true;  ///< knowledge changed since the last negotiation
  static constexpr std::size_t kDropsLogged = 256;
  std::set<std::string> drops_logged_;  ///< "what: why" of every drop logged
  std::optional<msg::Trajectory> published_;
  std::uint32_t revision_ = 0;
  std::optional<std::uint32_t> beacon_curve_revision_;  ///< revision of the curve it was told
  double finished_at_wall_s_ = 0.0;                     ///< when it arrived or failed
  Vec3 failed_at_ = Vec3::Zero();
  int rejoins_ = 0;
  int reroutes_ = 0;
  std::set<VehicleId> launched_without_;  ///< silent vehicles this one launched without
  /// Since when this vehicle waits to launch for a vehicle above, and the last one it named.
  std::optional<double> waiting_since_wall_s_;
  std::optional<VehicleId> waiting_for_;
};

}  // namespace swarm::agent
