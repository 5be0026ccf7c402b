#pragma once
/// Flight supervision: owns the trajectory being flown (knots from the launch), its route and
/// waypoint times; checks the rest of it against threats and the static map, and replaces it
/// by a replan from a splice ahead when it is no longer clear (issue 4; the thesis's responses of
/// §3.3–3.4, made by re-fitting from the splice, see plan/replan.h).

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "swarm/agent/log.h"
#include "swarm/conflict/negotiation.h"
#include "swarm/core/sim_clock.h"
#include "swarm/plan/replan.h"
#include "swarm/plan/validity.h"

namespace swarm::agent {

/// Options of flight supervision.
struct FlightOptions {
  /// Period of the in-flight check, wall seconds (also run whenever something new is heard).
  double check_period_wall_s = 0.2;
  /// An in-flight change takes effect this long (wall) after it is decided and published.
  double replan_delay_wall_s = 0.4;
  /// The curve ends this close to the goal when the vehicle has arrived (not parked short).
  double at_goal_m = 0.05;
  /// Giving way in flight delays the arrival by at most this much (simulated seconds) beyond the
  /// trajectory's arrival at its launch (or at its last resume, stop or re-route); past it the
  /// vehicle brakes on its path instead of slowing further (plan::ReplanInput::latest_end_s).
  double max_delay_sim_s = 120.0;
  /// A resume with no route around the regions kept out of tries again with them shrunk to this
  /// fraction, as a launch's re-route does (VehicleOptions::fromScenario: 1.05 over
  /// NegotiatorOptions::keep_out_margin): a goal among neighbours' goals 1.5 m away is reached
  /// only between their regions (swarm64: vehicle 24 parked at its start for nine minutes,
  /// route_unrepairable around 117 regions). The resume's timing check decides what is clear.
  double tight_keep_out_fraction = 1.0;
  plan::ReplanOptions replan;
  plan::MakeWayOptions make_way;
  /// Throws std::invalid_argument naming the bad field and value.
  void validate() const;
};

/// The threats a check weighs: `trigger` is what this vehicle must give way to (a conflict with
/// it starts a replan), `validate` is everything known (a new curve must pass all of it).
struct FlightThreats {
  plan::Threats trigger;
  plan::Threats validate;
  /// Where vehicles stand still for ever: a vehicle parked short of its goal plans its way on
  /// around these (timing cannot pass them).
  std::vector<roadmap::KeepOut> standing;
  /// The published trajectories of lost peers: cut off, they most likely fly on by them.
  plan::Threats lost_plans;
  /// `validate` without the lost peers (those of lost_plans): their trajectories and the regions
  /// they may be in. When nothing clears those, a replan still keeps clear of these.
  plan::Threats heard() const;
  /// Where other vehicles still have to pass (their paths ahead and their goals): a vehicle that
  /// must wait does not wait there, it makes way (plan::makeWay).
  std::vector<roadmap::KeepOut> needed;
};

/// Reads the wall clock (UNIX seconds) in the middle of a step. Empty: the step's time stands for
/// the whole step (in-memory tests, whose time is virtual).
using WallClock = std::function<double()>;

/// One vehicle's flight. Not thread-safe: owned by the vehicle loop.
class FlightSupervisor {
 public:
  /// `wall_now` tells how long a check took: a replan computed so slowly that the body has
  /// already passed its splice is discarded (committing it would make the body jump), and the
  /// next checks splice further ahead.
  FlightSupervisor(FlightOptions options, Vec3 goal_m, SimClock clock, LogFn log,
                   WallClock wall_now = {});

  /// Launches: flies `curve` (knots in simulated seconds from the launch) from launch_wall_s.
  void launch(spline::BSpline curve, std::vector<Vec3> route, std::vector<double> route_times,
              double launch_wall_s, double now_wall_s);
  bool launched() const { return curve_.has_value(); }
  const spline::BSpline& curve() const { return *curve_; }
  /// Samples of the committed curve's geometry before a thesis knot shift, the samples its peers
  /// hold of it (PeerTable): both vehicles of a pair then read the same meeting times and agree
  /// on who passes first in flight (conflict::passesFirstInFlight).
  const conflict::PathSamples& path() const { return path_; }
  double launch_wall_s() const { return launch_wall_s_; }
  /// Simulated seconds since the launch at now.
  double flightTime_sim_s(double now_wall_s) const {
    return clock_.elapsedSim_s(launch_wall_s_, now_wall_s);
  }
  /// Where the body is at now (at the curve's end once it has ended).
  Vec3 position(double now_wall_s) const;
  /// The body's velocity at now, metres per wall second (what a state reports).
  Vec3 velocity_mps_wall(double now_wall_s) const;
  /// The curve has ended at the goal.
  bool arrivedAt(double now_wall_s) const;
  /// The curve has ended short of the goal (after a stop on the path): only then does a check
  /// plan on around FlightThreats::standing.
  bool parkedShortOfGoal(double now_wall_s) const;

  /// Something new was heard: check at the next opportunity.
  void markDirty() { dirty_ = true; }
  /// A check is due (something new, or the period elapsed).
  bool checkDue(double now_wall_s) const { return dirty_ || now_wall_s >= next_check_wall_s_; }
  /// The check and, on a conflict, the replan (time scaling, detour, static detour, resume, or a
  /// stop on the path), seeing the world's static map only through a plan::ValidityChecker. Returns
  /// true when the flown trajectory changed (the caller publishes).
  bool check(double now_wall_s, const FlightThreats& threats, const plan::World& world,
             const plan::PlanOptions& plan);
  /// In-flight trajectory changes so far.
  int replans() const { return replans_; }

 private:
  /// When no replan clears `validate` because of a lost peer: the replan that clears `heard`
  /// (FlightThreats::heard), if the current trajectory meets a vehicle heard; else not ok.
  plan::ReplanResult clearOfTheHeard(const plan::ReplanInput& in, const plan::Threats& heard,
                                     const plan::ValidityChecker& validity,
                                     const plan::PlanOptions& plan) const;
  FlightOptions options_;
  Vec3 goal_m_;
  SimClock clock_;
  LogFn log_;
  std::optional<spline::BSpline> curve_;
  conflict::PathSamples path_;
  std::vector<Vec3> route_;
  std::vector<double> route_times_;
  double launch_wall_s_ = 0.0;
  /// Latest arrival (knot time) a slow-down or detour may have (FlightOptions::max_delay_sim_s).
  double latest_end_s_ = 0.0;
  double next_check_wall_s_ = 0.0;
  bool dirty_ = false;
  WallClock wall_now_;
  /// Wall seconds the slow checks took of late (the peak, halved at every check): a replan's
  /// splice lies at least 1.5 times this ahead of the body.
  double check_cost_wall_s_ = 0.0;
  /// When a resume that fails is next reported at info level (wall seconds).
  double next_parked_report_wall_s_ = 0.0;
  static constexpr double kParkedReportWall_s = 10.0;
  int replans_ = 0;
};

}  // namespace swarm::agent
