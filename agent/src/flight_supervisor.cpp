#include "swarm/agent/flight_supervisor.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>

#include "swarm/agent/state_beacon.h"
#include "swarm/core/format.h"
#include "swarm/spline/thesis_spline.h"

namespace swarm::agent {

void FlightOptions::validate() const {
  const auto check = [](double v, const char* name) {
    if (!(v > 0.0) || !std::isfinite(v)) {
      throw std::invalid_argument(std::string("flight: ") + name + " must be positive (" +
                                  core::fmt(v) + ")");
    }
  };
  check(check_period_wall_s, "check_period_wall_s");
  check(replan_delay_wall_s, "replan_delay_wall_s");
  check(at_goal_m, "at_goal_m");
  if (!(tight_keep_out_fraction > 0.0) || tight_keep_out_fraction > 1.0) {
    throw std::invalid_argument("flight: tight_keep_out_fraction must lie in (0, 1] (" +
                                core::fmt(tight_keep_out_fraction) + ")");
  }
  if (!(max_delay_sim_s >= 0.0) || !std::isfinite(max_delay_sim_s)) {
    throw std::invalid_argument("flight: max_delay_sim_s must be finite and not negative (" +
                                core::fmt(max_delay_sim_s) + ")");
  }
}

FlightSupervisor::FlightSupervisor(FlightOptions options, Vec3 goal_m, SimClock clock, LogFn log,
                                   WallClock wall_now)
    : options_(std::move(options)),
      goal_m_(goal_m),
      clock_(clock),
      log_(std::move(log)),
      wall_now_(std::move(wall_now)) {
  options_.validate();
}

void FlightSupervisor::launch(spline::BSpline curve, std::vector<Vec3> route,
                              std::vector<double> route_times, double launch_wall_s,
                              double now_wall_s) {
  curve_ = std::move(curve);
  path_ = conflict::samplePath(spline::withoutKnotShift(*curve_));
  route_ = std::move(route);
  route_times_ = std::move(route_times);
  launch_wall_s_ = launch_wall_s;
  latest_end_s_ = curve_->tEnd() + options_.max_delay_sim_s;
  next_check_wall_s_ = now_wall_s + options_.check_period_wall_s;
}

Vec3 FlightSupervisor::position(double now_wall_s) const {
  return bodyOnCurve(*curve_, flightTime_sim_s(now_wall_s));
}

Vec3 FlightSupervisor::velocity_mps_wall(double now_wall_s) const {
  return bodyVelocityOnCurve_mps_wall(*curve_, flightTime_sim_s(now_wall_s), clock_);
}

bool FlightSupervisor::arrivedAt(double now_wall_s) const {
  return flightTime_sim_s(now_wall_s) >= curve_->tEnd() &&
         (curve_->eval(curve_->tEnd()) - goal_m_).norm() < options_.at_goal_m;
}

bool FlightSupervisor::parkedShortOfGoal(double now_wall_s) const {
  return flightTime_sim_s(now_wall_s) >= curve_->tEnd() &&
         (curve_->eval(curve_->tEnd()) - goal_m_).norm() >= options_.at_goal_m;
}

plan::Threats FlightThreats::heard() const {
  std::set<VehicleId> lost;
  for (const conflict::Obstruction& o : lost_plans.moving) lost.insert(o.id);
  plan::Threats out;
  for (const conflict::Obstruction& o : validate.moving) {
    if (!lost.count(o.id)) out.moving.push_back(o);
  }
  return out;
}

plan::ReplanResult FlightSupervisor::clearOfTheHeard(const plan::ReplanInput& in,
                                                     const plan::Threats& heard,
                                                     const plan::ValidityChecker& validity,
                                                     const plan::PlanOptions& plan) const {
  // A lost peer's region can wall off every way on; keeping the current trajectory then ignored
  // a live vehicle it was about to meet (swarm64: two vehicles at 0.009 m beside a lost one).
  if (plan::trajectoryClear(*curve_, in.start_sim_s, in.splice_time_s, heard, validity)) {
    return {plan::ReplanStatus::kNoClearDetour, {}, {}};
  }
  return plan::avoidMoving(in, heard, validity, plan, options_.replan);
}

bool FlightSupervisor::check(double now_wall_s, const FlightThreats& threats,
                             const plan::World& world, const plan::PlanOptions& plan) {
  const plan::WorldValidity validity(world, plan);
  dirty_ = false;
  next_check_wall_s_ = now_wall_s + options_.check_period_wall_s;
  // The step may have spent a while before this check: splice from where the body is now.
  const double begun_wall_s = wall_now_ ? wall_now_() : now_wall_s;
  const double t_rel = flightTime_sim_s(begun_wall_s);
  const double start_sim = clock_.toSim_s(launch_wall_s_);
  plan::ReplanInput in;
  in.current = &*curve_;
  in.start_sim_s = start_sim;
  // A vehicle still hovering at its start after a launch delay changes what follows the hover.
  const double lead_wall_s = std::max(options_.replan_delay_wall_s, 1.5 * check_cost_wall_s_);
  in.splice_time_s =
      plan::spliceTimeOn(*curve_, std::max(t_rel + lead_wall_s * clock_.scale(), curve_->tBegin()));
  in.route = route_;
  in.route_times = route_times_;
  in.goal_m = goal_m_;
  in.latest_end_s = latest_end_s_;
  if (wall_now_) {
    // Search for at most half the time left before the body reaches the splice: what is left
    // answers with a stop, and the replan is published before the splice is flown.
    const double deadline_wall_s =
        begun_wall_s + 0.5 * std::max(in.splice_time_s - t_rel, 0.0) / clock_.scale();
    in.out_of_time = [this, deadline_wall_s] { return wall_now_() > deadline_wall_s; };
  }
  const bool parked = parkedShortOfGoal(begun_wall_s);
  const bool blocked = plan::routeBlocked(in, validity);
  std::string why = blocked ? "new static obstacle on the route" : "";
  const bool clear =
      !blocked && plan::trajectoryClear(*curve_, start_sim, t_rel, threats.trigger, validity, &why);
  if (clear && !parked) return false;
  plan::ReplanResult result;
  if (clear) {
    std::vector<double> fractions{1.0};
    if (options_.tight_keep_out_fraction < 1.0) {
      fractions.push_back(options_.tight_keep_out_fraction);
    }
    // Last, without the negotiation's keep-outs round blockers' paths: flown and left long ago
    // they can wall off the only way home (fr079_corridor6 at 300 ms: 85 regions round vehicle
    // 2's path kept vehicle 3 parked by its start after everyone else had arrived). The resumed
    // trajectory is still checked against every vehicle's trajectory.
    for (const bool blocker_paths : {true, false}) {
      if (!blocker_paths && plan.query.keep_out.empty()) break;
      for (const double fraction : fractions) {
        plan::PlanOptions around = plan;
        if (!blocker_paths) around.query.keep_out.clear();
        around.query.keep_out.insert(around.query.keep_out.end(), threats.standing.begin(),
                                     threats.standing.end());
        for (roadmap::KeepOut& k : around.query.keep_out) k.radius_m *= fraction;
        result = plan::resumeToGoal(in, threats.validate, plan::WorldValidity(world, around),
                                    around, options_.replan);
        if (result.status != plan::ReplanStatus::kRouteUnrepairable) break;
      }
      if (result.status != plan::ReplanStatus::kRouteUnrepairable) break;
    }
    why = "parked short of the goal";
  } else if (blocked) {
    result = plan::avoidStatic(in, threats.validate, validity, plan, options_.replan);
  } else {
    result = plan::avoidMoving(in, threats.validate, validity, plan, options_.replan);
  }
  if (!result.ok() && parked) {
    // Said at info every kParkedReportWall_s, so a vehicle that never resumes says why.
    const bool report = begun_wall_s >= next_parked_report_wall_s_;
    if (report) next_parked_report_wall_s_ = begun_wall_s + kParkedReportWall_s;
    log_(report ? "info" : "debug",
         std::string("parked short of the goal, no resume yet (") + plan::toString(result.status) +
             (result.blocker.empty() ? "" : ": " + result.blocker) + ", " +
             std::to_string(threats.standing.size()) + " standing regions)");
  }
  if (!result.ok() && parked && plan::insideAny(position(begun_wall_s), threats.needed)) {
    // Parked where another vehicle still has to pass: it may wait for this one to leave.
    result = plan::makeWay(in, threats.validate, threats.needed, validity, plan, options_.make_way);
    why = "parked in the way of others";
  }
  if (!result.ok() && !parked) {
    // Nothing is clear: brake on the path if that meets the conflict later than flying on.
    plan::ReplanResult stop = plan::stopOnPath(in, validity, plan, options_.replan);
    if (stop.ok() &&
        plan::insideAny(stop.replan.curve.eval(stop.replan.curve.tEnd()), threats.needed)) {
      // The stop would wait where another vehicle still has to pass: make way instead.
      plan::ReplanResult aside =
          plan::makeWay(in, threats.validate, threats.needed, validity, plan, options_.make_way);
      if (aside.ok()) stop = std::move(aside);
    }
    const double now_conflict =
        plan::firstConflictTime(*curve_, start_sim, in.splice_time_s, threats.validate, validity);
    // Nor brake into where a lost peer flies by its published plan while flying on keeps clear
    // of it: cut off from each other, two vehicles that both keep their agreed plans stay apart.
    const auto intoLostPlans = [&] {
      return plan::firstConflictTime(stop.replan.curve, start_sim, in.splice_time_s,
                                     threats.lost_plans, validity) <
             plan::firstConflictTime(*curve_, start_sim, in.splice_time_s, threats.lost_plans,
                                     validity);
    };
    const bool stop_helps = stop.ok() &&
                            plan::firstConflictTime(stop.replan.curve, start_sim, in.splice_time_s,
                                                    threats.validate, validity) > now_conflict &&
                            !intoLostPlans();
    // A stop that a vehicle heard still runs into waits for it to give way; clearing every vehicle
    // heard, when only where lost ones may be stands in the way, does not.
    plan::ReplanResult heard;
    if (!threats.lost_plans.moving.empty()) {
      const plan::Threats surely = threats.heard();
      if (!stop_helps || !plan::trajectoryClear(stop.replan.curve, start_sim, in.splice_time_s,
                                                surely, validity)) {
        heard = clearOfTheHeard(in, surely, validity, plan);
      }
    }
    if (heard.ok()) {
      why += "; clear of every vehicle heard, not of where lost ones may be";
      result = std::move(heard);
    } else if (stop_helps) {
      if (stop.replan.kind == plan::ReplanKind::kStop) stop.replan.note = "nothing clear, braking";
      result = std::move(stop);
    } else {
      log_("warn", "no clear trajectory from the splice (" + why + ": " +
                       plan::toString(result.status) + "); keeping the current one");
    }
  }
  const double done_wall_s = wall_now_ ? wall_now_() : begun_wall_s;
  if (in.outOfTime()) {
    log_("debug", "in-flight search cut short at its deadline: the check took " +
                      core::fmt(done_wall_s - begun_wall_s) + " s wall");
  }
  check_cost_wall_s_ = std::max(done_wall_s - begun_wall_s, 0.5 * check_cost_wall_s_);
  if (!result.ok()) return false;
  plan::Replan* r = &result.replan;
  if (r->splice_time_s <= flightTime_sim_s(done_wall_s)) {
    log_("warn", "replan discarded: it took " + core::fmt(done_wall_s - begun_wall_s) +
                     " s wall and the body has passed its splice at " +
                     core::fmt(r->splice_time_s) + " s (at " +
                     core::fmt(flightTime_sim_s(done_wall_s)) +
                     " s now); checking again with a longer lead");
    dirty_ = true;
    return false;
  }
  curve_ = std::move(r->curve);
  if (r->kind != plan::ReplanKind::kTimeScaled && r->kind != plan::ReplanKind::kDetour) {
    latest_end_s_ = curve_->tEnd() + options_.max_delay_sim_s;
  }
  path_ = conflict::samplePath(spline::withoutKnotShift(*curve_));
  route_ = std::move(r->route);
  route_times_ = std::move(r->route_times);
  ++replans_;
  log_("info", std::string("replanned in flight (") + plan::toString(r->kind) +
                   (r->note.empty() ? "" : ", " + r->note) + ") because of " + why +
                   ": splice at " + core::fmt(r->splice_time_s) + " s, arrival at " +
                   core::fmt(curve_->tEnd()) + " s");
  return true;
}

}  // namespace swarm::agent
