#include "swarm/agent/vehicle.h"

#include <algorithm>
#include <limits>
#include <stdexcept>

#include "swarm/core/format.h"

namespace swarm::agent {
namespace {

using core::fmt;

/// The second try of a re-route keeps this multiple of the required distance from the regions'
/// centres instead of NegotiatorOptions::keep_out_margin (1.25 by default).
constexpr double kTightKeepOutMargin = 1.05;

std::set<VehicleId> rosterOf(const config::Scenario& scenario) {
  std::set<VehicleId> roster;
  for (const config::VehicleSpec& v : scenario.vehicles) roster.insert(v.id);
  return roster;
}

std::string where(const Vec3& p) {
  return "(" + fmt(p.x()) + ", " + fmt(p.y()) + ", " + fmt(p.z()) + ")";
}

}  // namespace

VehicleOptions VehicleOptions::fromScenario(const config::Scenario& scenario) {
  const config::RuntimeOptions& rt = scenario.runtime;
  VehicleOptions o;
  o.membership.mode = scenario.membership;
  o.membership.stranger_radius_m = scenario.separation_m;
  o.health.peer_silence_wall_s = rt.peer_silence_wall_s;
  o.negotiation.separation_m = scenario.separation_m;
  o.negotiation.max_delay_sim_s = rt.max_delay_sim_s;
  o.negotiation.rescaling = scenario.trajectory.rescaling;
  o.negotiation.rescale_step_s = scenario.trajectory.rescale_step_s;
  o.launch.negotiation_window_wall_s = rt.negotiation_window_wall_s;
  o.launch.launch_guard_wall_s = rt.launch_guard_wall_s;
  o.launch.peer_wait_wall_s = rt.peer_wait_wall_s;
  o.flight.check_period_wall_s = rt.check_period_wall_s;
  o.flight.replan_delay_wall_s = rt.replan_delay_wall_s;
  o.flight.max_delay_sim_s = rt.max_delay_sim_s;
  o.flight.tight_keep_out_fraction =
      std::min(1.0, kTightKeepOutMargin / o.negotiation.keep_out_margin);
  o.obstructions.give_way_wall_s = 2.0 * rt.check_period_wall_s + rt.replan_delay_wall_s;
  o.validate();
  return o;
}

void VehicleOptions::validate() const {
  membership.validate();
  health.validate();
  obstructions.validate();
  negotiation.validate();
  launch.validate();
  obstacles.validate();
  flight.validate();
  if (!(final_announce_wall_s >= 0.0)) {
    throw std::invalid_argument("vehicle: final_announce_wall_s must not be negative (" +
                                fmt(final_announce_wall_s) + ")");
  }
}

Vehicle::Vehicle(const config::Scenario& scenario, VehicleId id, plan::World& world,
                 Transport& transport, double boot_time_s, LogFn log,
                 std::optional<Vec3> resume_from, WallClock wall_now)
    : scenario_(scenario),
      id_(id),
      world_(world),
      transport_(transport),
      log_(std::move(log)),
      options_(VehicleOptions::fromScenario(scenario)),
      clock_(scenario.runtime.time_scale),
      boot_wall_s_(boot_time_s),
      resume_from_(resume_from),
      membership_(options_.membership, rosterOf(scenario), log_),
      peers_(id, world.digest(), options_.health.clock),
      health_(id, rosterOf(scenario), options_.health, log_),
      view_(options_.obstructions, scenario, health_, id),
      negotiator_(options_.negotiation, id,
                  [this](const spline::BSpline& c) { return admissible(c); }),
      launch_(options_.launch, id, boot_time_s),
      obstacles_(options_.obstacles, log_),
      flight_(options_.flight, scenario.vehicle(id)->goal_m, clock_, log_, std::move(wall_now)),
      beacon_(transport, id, scenario.stateRateHz(), clock_) {}

void Vehicle::step(double now_s) {
  if (finished_) return;
  health_.beginStep(now_s, peers_);
  if (phase_ == msg::Phase::kPlanning) plan(now_s);
  ingest(now_s);
  health_.reviewDigests(peers_, now_s, world_.digest());
  if (phase_ == msg::Phase::kNegotiating) {
    negotiate(now_s);
    decideLaunch(now_s);
  }
  if (phase_ == msg::Phase::kFlying || phase_ == msg::Phase::kArrived) fly(now_s);
  if (phase_ == msg::Phase::kFailed &&
      now_s - finished_at_wall_s_ >= options_.final_announce_wall_s) {
    finished_ = true;
  }
  if (phase_ != msg::Phase::kFailed && phase_ != msg::Phase::kArrived &&
      now_s - boot_wall_s_ > scenario_.runtime.timeout_wall_s) {
    fail("timed out after " + fmt(scenario_.runtime.timeout_wall_s) + " s", now_s);
  }
  syncBeacon();
  beacon_.tick(now_s);
}

void Vehicle::syncBeacon() {
  if (phase_ == msg::Phase::kPlanning) return;
  const BeaconFacts facts{phase_, published_ ? published_->revision : 0, health_.heardList(peers_)};
  if (phase_ == msg::Phase::kNegotiating) {
    // The heartbeat goes on while the vehicle waits at its start, whatever it waits for.
    beacon_.standAt(negotiator_.base().curve.eval(negotiator_.base().curve.tBegin()), facts);
  } else if (phase_ == msg::Phase::kFailed) {
    beacon_.standAt(failed_at_, facts);
  } else if (beacon_curve_revision_ != facts.revision) {
    beacon_.fly(flight_.curve(), flight_.launch_wall_s(), facts);
    beacon_curve_revision_ = facts.revision;
  } else {
    beacon_.update(facts);
  }
}

Vec3 Vehicle::start() const {
  return resume_from_ ? *resume_from_ : scenario_.vehicle(id_)->start_m;
}

std::vector<Vec3> Vehicle::viaAhead() const {
  const config::VehicleSpec& spec = *scenario_.vehicle(id_);
  if (!resume_from_ || spec.via_m.empty()) return spec.via_m;
  // Resumed from its body: the via points after the route segment nearest to it.
  std::vector<Vec3> route{spec.start_m};
  route.insert(route.end(), spec.via_m.begin(), spec.via_m.end());
  route.push_back(spec.goal_m);
  std::size_t nearest = 0;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i + 1 < route.size(); ++i) {
    const double dist =
        (roadmap::closestOnSegment(route[i], route[i + 1], *resume_from_) - *resume_from_).norm();
    if (dist < best) {
      best = dist;
      nearest = i;
    }
  }
  return {spec.via_m.begin() + static_cast<long>(std::min(nearest, spec.via_m.size())),
          spec.via_m.end()};
}

plan::VehiclePlan Vehicle::planRoute(const plan::PlanOptions& options) const {
  return plan::planVehicle(world_, start(), scenario_.vehicle(id_)->goal_m, options, viaAhead());
}

bool Vehicle::admissible(const spline::BSpline& curve) const {
  const plan::PlanOptions o = planOptions();
  const spline::LimitBounds b = spline::limitBounds(curve, o.fit.bound_relative_tolerance);
  return b.speed_mps <= o.fit.v_max_mps && b.accel_mps2 <= o.fit.a_max_mps2 &&
         plan::curveFree(curve, {curve.tBegin(), curve.tEnd()}, world_.map(),
                         world_.safetyDistance(), o.curve_check_tolerance_m);
}

void Vehicle::plan(double now_wall_s) {
  if (resume_from_) log_("info", "resuming from the body's position " + where(*resume_from_));
  plan::VehiclePlan p = planRoute(plan::planOptionsFor(scenario_));
  if (p.status != PlanStatus::kOk) {
    fail(std::string("planning failed: ") + std::string(toString(p.status)), now_wall_s);
    return;
  }
  const std::size_t waypoints = p.waypoints.size();
  negotiator_.setBase(std::move(*p.spline), std::move(p.waypoints), std::move(p.waypoint_times));
  launch_.planReady(now_wall_s);
  phase_ = msg::Phase::kNegotiating;
  log_("info", "vehicle " + std::to_string(id_.value()) + " planned: " + std::to_string(waypoints) +
                   " waypoints, " + fmt(negotiator_.base().length_m()) + " m, " +
                   fmt(negotiator_.base().curve.duration()) + " s; launch proposed at " +
                   core::fmtWallClock(launch_.launch_wall_s()));
  publishTrajectory(negotiator_.base().curve, msg::TrajectoryStatus::kNegotiating);
}

void Vehicle::logDrop(const std::string& what, const std::string& why) {
  if (drops_logged_.size() >= kDropsLogged) return;
  if (!drops_logged_.insert(what + ": " + why).second) return;
  log_("warn",
       "dropped " + what + ": " + why +
           (drops_logged_.size() == kDropsLogged ? " (further kinds of drop not logged)" : ""));
}

void Vehicle::ingest(double now_wall_s) {
  Inbox in = transport_.poll();
  // " (writer GUID)" of sample i, when the transport names its writers.
  const auto writerOf = [](const std::vector<std::string>& writers, std::size_t i) {
    return i < writers.size() ? " (writer " + writers[i] + ")" : std::string();
  };
  for (msg::Obstacle& o : membership_.screen(in, now_wall_s, clock_)) {
    in.obstacles.push_back(std::move(o));
  }
  peers_.countUndecodable(in.undecodable);
  for (std::size_t i = 0; i < in.trajectories.size(); ++i) {
    const msg::Trajectory& t = in.trajectories[i];
    std::string why;
    if (!peers_.offer(t, now_wall_s, why)) {
      if (!why.empty()) {
        logDrop("trajectory from vehicle " + std::to_string(t.vehicle.value()) +
                    writerOf(in.trajectory_writers, i),
                why);
      }
      continue;
    }
    negotiation_dirty_ = true;
    flight_.markDirty();
    epoch_.observe(t);
    log_("debug", "trajectory of vehicle " + std::to_string(t.vehicle.value()) + " revision " +
                      std::to_string(t.revision) + ", launch " + fmt(t.launch_wall_s));
    const Peer& peer = peers_.peers().at(t.vehicle);
    // A corrected clock is known only to within the tolerance: proposals that close are not
    // later (else two vehicles with skewed clocks push each other's launch forever). Only a
    // vehicle whose path meets this one's moves its launch: trajectories carry absolute times,
    // so vehicles apart need no common launch, and a swarm-wide one made everybody wait for the
    // slowest negotiation anywhere.
    const double corr = health_.clockCorrection_s(peer);
    const double deadband = corr != 0.0 ? options_.health.clock.tolerance_wall_s : 0.0;
    if (phase_ == msg::Phase::kNegotiating && t.status == msg::TrajectoryStatus::kNegotiating &&
        !peer.digest_mismatch && negotiator_.meets(t.vehicle, peer) &&
        launch_.consider(t.launch_wall_s + corr, deadband, now_wall_s)) {
      log_("info", "adopted launch " + core::fmtWallClock(launch_.launch_wall_s()) +
                       " from vehicle " + std::to_string(t.vehicle.value()));
    }
  }
  for (std::size_t i = 0; i < in.states.size(); ++i) {
    const msg::VehicleState& s = in.states[i];
    std::string why;
    if (!peers_.offerState(s, in.stateReceivedWall_s(i, now_wall_s), why)) {
      logDrop(
          "state from vehicle " + std::to_string(s.vehicle.value()) + writerOf(in.state_writers, i),
          why);
    }
  }
  const HealthReview review = health_.review(in, peers_, now_wall_s, published_.has_value());
  if (review.changed) {
    negotiation_dirty_ = true;
    flight_.markDirty();
  }
  if (review.republish) republish();
  applyObstacles(in.obstacles, now_wall_s);
  if (scenario_.sensing.mode == config::SensingMode::kSensed) {
    const std::vector<msg::Obstacle> seen =
        obstacles_.sense(scenario_, now_wall_s, bodyPosition(now_wall_s), epoch_.wallTime_s());
    for (const msg::Obstacle& o : seen) transport_.publishObstacle(o);
    applyObstacles(seen, now_wall_s);
  }
}

void Vehicle::applyObstacles(const std::vector<msg::Obstacle>& obstacles, double now_wall_s) {
  const ObstacleUpdate u = obstacles_.ingest(obstacles, world_);
  if (u.changed) {
    negotiation_dirty_ = true;
    flight_.markDirty();
  }
  if (u.digests.empty()) return;
  for (const std::string& d : u.digests) peers_.addOwnDigest(d, now_wall_s);
  if (phase_ == msg::Phase::kNegotiating && negotiator_.hasBase()) {
    const spline::BSpline& base = negotiator_.base().curve;
    const plan::PlanOptions opts = planOptions();
    if (!plan::curveFree(base, {base.tBegin(), base.tEnd()}, world_.map(), world_.safetyDistance(),
                         opts.curve_check_tolerance_m)) {
      plan::VehiclePlan p = planRoute(opts);
      if (p.status != PlanStatus::kOk) {
        fail(std::string("replanning around a new obstacle failed: ") +
                 std::string(toString(p.status)),
             now_wall_s);
        return;
      }
      negotiator_.setBase(std::move(*p.spline), std::move(p.waypoints),
                          std::move(p.waypoint_times));
      log_("info", "replanned before launch around a new obstacle: " +
                       fmt(negotiator_.base().length_m()) + " m");
      publishTrajectory(negotiator_.base().curve, msg::TrajectoryStatus::kNegotiating);
      return;
    }
  }
  // Announce the new digest (same curve) so every peer can verify the roadmaps still agree.
  if (published_) republish();
}

void Vehicle::negotiate(double now_wall_s) {
  if (!negotiation_dirty_ || launch_.holdingForUnheard()) return;
  negotiation_dirty_ = false;
  NegotiationRound round;
  const bool frozen = published_ && launch_.frozen(now_wall_s);
  std::vector<conflict::Obstruction> higher = negotiator_.obstructionsAbove(
      peers_, health_, view_, now_wall_s,
      frozen ? PeerObstructions::Viewer::kLaunching : PeerObstructions::Viewer::kPlanning, &round);
  // Predicted obstacles move with now: any of them makes the inputs new.
  for (conflict::Obstruction& o :
       obstacles_.obstructions(now_wall_s, clock_, world_.bounds(), world_.safetyDistance())) {
    higher.push_back(std::move(o));
    round.inputs.push_back(now_wall_s);
  }
  for (VehicleId v : health_.neverHeard(peers_)) round.inputs.push_back(-1.0 - v.value());
  for (conflict::Obstruction& o : view_.unheardStarts(peers_, now_wall_s)) {
    higher.push_back(std::move(o));
  }
  const double launch_sim_s = clock_.toSim_s(launch_.launch_wall_s());
  round.inputs.push_back(launch_sim_s);
  const std::string where_ranked =
      "rank " + std::to_string(round.rank) + " of " + std::to_string(round.ranked);
  if (frozen) {
    negotiator_.checkFrozen(higher, launch_sim_s);
    log_("debug", "checked frozen trajectory: " + where_ranked +
                      (negotiator_.resolved() ? ", clear" : ", in conflict"));
    return;
  }
  // What peers hold must be this negotiation: after a hold the vehicle negotiates again.
  const bool published_stale = !published_ ||
                               published_->status != msg::TrajectoryStatus::kNegotiating ||
                               published_->launch_wall_s != launch_.launch_wall_s();
  round = negotiator_.rescale(higher, launch_sim_s, round);
  if (round.skipped && !published_stale) return;
  if (!round.skipped && !negotiator_.resolved() && reroute(higher, launch_sim_s)) {
    round.changed = true;
  }
  // A detour is worth its cost only against the whole swarm's plans (or once launching without
  // a silent one): a wait seen before everyone is heard is mostly for the unheard starts.
  const bool informed = health_.neverHeard(peers_).empty() || !launched_without_.empty();
  if (!round.skipped && informed && negotiator_.waitsLongEnoughToDetour() &&
      detour(higher, launch_sim_s)) {
    round.changed = true;
  }
  const conflict::RescaleResult& r = negotiator_.timing();
  log_("debug", "negotiated: " + where_ranked + ", stretch " + fmt(r.factor) + ", delay " +
                    fmt(r.delay_s) + (r.resolved ? "" : ", unresolved"));
  if (!r.resolved && r.blocker) {
    const spline::BSpline mine = negotiator_.rescaled();
    const conflict::TimedCurve timed = conflict::makeTimedCurve(mine, launch_sim_s);
    for (const conflict::Obstruction& o : higher) {
      if (o.id != *r.blocker) continue;
      const conflict::SeparationReport c = conflict::checkAgainst(timed, o);
      if (!c.inConflict()) continue;
      log_("debug", "conflict with vehicle " + std::to_string(o.id.value()) + " at " +
                        fmt(*c.t_conflict_s - launch_sim_s) + " s after launch: here " +
                        where(c.p_conflict_a) + ", it " + where(c.p_conflict_b) + ", " +
                        fmt((c.p_conflict_a - c.p_conflict_b).norm()) + " m, short of " +
                        fmt(o.required_m) + " m by " +
                        fmt(o.required_m - (c.p_conflict_a - c.p_conflict_b).norm()) + " m");
    }
  }
  if (!r.resolved) {
    log_("warn", "cannot yet pass vehicle " +
                     (r.blocker ? std::to_string(r.blocker->value()) : std::string("?")) +
                     " by time scaling; will relaunch later if still blocked at launch");
  }
  if (round.changed || published_stale) {
    publishTrajectory(negotiator_.rescaled(), msg::TrajectoryStatus::kNegotiating);
  }
}

bool Vehicle::reroute(const std::vector<conflict::Obstruction>& higher, double launch_sim_s) {
  const Vec3 goal = scenario_.vehicle(id_)->goal_m;
  const std::optional<VehicleId> blocker = negotiator_.timing().blocker;
  const bool grew =
      negotiator_.standIn(negotiator_.standingRegions(higher, goal)) ||
      (blocker && negotiator_.meetsHeadOn(higher, *blocker) &&
       negotiator_.keepOutOf(negotiator_.pathRegions(higher, *blocker, start(), goal)));
  const bool retry = !grew && negotiator_.mayRetryReroute();
  if (!grew && !retry) return false;
  const std::string around =
      std::to_string(negotiator_.keepOuts().size()) +
      " regions where vehicles or strangers stand still or vehicles fly head-on";
  // The regions' margin leaves room for the curve's deviation from its route; in a corridor
  // barely wide enough for two vehicles abreast it closes the way, so a route nearer the
  // separation itself is tried next (the rescaling's conflict check is what decides).
  bool routed = false;
  for (const double margin : {1.0, options_.flight.tight_keep_out_fraction}) {
    plan::PlanOptions opts = planOptions();
    for (roadmap::KeepOut& k : opts.query.keep_out) k.radius_m *= margin;
    plan::VehiclePlan p = planRoute(opts);
    if (p.status != PlanStatus::kOk) continue;
    routed = true;
    if (negotiator_.adoptIfResolves(std::move(*p.spline), std::move(p.waypoints),
                                    std::move(p.waypoint_times), higher, launch_sim_s)) {
      ++reroutes_;
      if (retry) negotiator_.retriedRerouteAdopted();
      log_("info", std::string(retry ? "re-routed again" : "re-routed") + " around " + around +
                       (margin < 1.0 ? ", keeping nearer them" : "") + ": " +
                       fmt(negotiator_.base().length_m()) + " m, stretch " +
                       fmt(negotiator_.timing().factor) + ", delay " +
                       fmt(negotiator_.timing().delay_s) + " s");
      return true;
    }
  }
  if (!routed) {
    log_("warn", "no route around " + around);
  } else {
    log_("info", "a route around " + around + " exists but timing still cannot pass");
  }
  return false;
}

bool Vehicle::detour(const std::vector<conflict::Obstruction>& higher, double launch_sim_s) {
  const VehicleId blocker = *negotiator_.timing().blocker;
  const double wait_s = negotiator_.waitCost_s();
  const std::vector<roadmap::KeepOut> regions =
      negotiator_.detourRegions(higher, blocker, start(), scenario_.vehicle(id_)->goal_m);
  if (regions.empty()) return false;
  plan::PlanOptions opts = planOptions();
  opts.query.keep_out.insert(opts.query.keep_out.end(), regions.begin(), regions.end());
  plan::VehiclePlan p = planRoute(opts);
  const std::string around = "vehicle " + std::to_string(blocker.value()) + "'s path";
  if (p.status != PlanStatus::kOk) {
    log_("debug", "no detour around " + around + ": " + std::string(toString(p.status)));
    return false;
  }
  if (!negotiator_.adoptIfEarlier(std::move(*p.spline), std::move(p.waypoints),
                                  std::move(p.waypoint_times), higher, launch_sim_s, regions,
                                  negotiator_.detourGain_s())) {
    log_("debug",
         "a detour around " + around + " arrives no earlier than waiting " + fmt(wait_s) + " s");
    return false;
  }
  ++reroutes_;
  log_("info", "detoured around " + around + " rather than wait " + fmt(wait_s) +
                   " s: " + fmt(negotiator_.base().length_m()) + " m, waits " +
                   fmt(negotiator_.waitCost_s()) + " s");
  return true;
}

plan::PlanOptions Vehicle::planOptions() const {
  plan::PlanOptions opts = plan::planOptionsFor(scenario_);
  opts.query.keep_out = negotiator_.keepOuts();
  return opts;
}

plan::PlanOptions Vehicle::flightPlanOptions() const {
  plan::PlanOptions opts = plan::planOptionsFor(scenario_);
  opts.query.keep_out = negotiator_.pathKeepOuts();
  return opts;
}

void Vehicle::logWaitingFor(std::optional<VehicleId> above, double now_wall_s) {
  if (!above || above == waiting_for_) return;
  if (!waiting_since_wall_s_) waiting_since_wall_s_ = now_wall_s;
  if (now_wall_s - *waiting_since_wall_s_ < kLongWaitForAbove_wall_s) return;
  waiting_for_ = above;
  log_("info", "waiting " + fmt(now_wall_s - *waiting_since_wall_s_) + " s to launch: vehicle " +
                   std::to_string(above->value()) +
                   ", ranked above and meeting this path, still negotiates");
}

std::string Vehicle::openConflict(double launch_wall_s) const {
  const auto who = [](VehicleId id) {
    return (id.value() & kObstacleIdBit) != 0
               ? "obstacle " + std::to_string(id.value() & ~kObstacleIdBit)
               : "vehicle " + std::to_string(id.value());
  };
  if (const std::optional<conflict::FirstConflict>& c = negotiator_.frozenConflict()) {
    return "the frozen trajectory meets " + who(c->with) + " " +
           fmt(c->t_sim_s - clock_.toSim_s(launch_wall_s)) + " s after the launch";
  }
  if (const std::optional<VehicleId> b = negotiator_.timing().blocker) {
    return "no timing passes " + who(*b);
  }
  return "no timing passes everyone ranked above";
}

void Vehicle::decideLaunch(double now_wall_s) {
  const double launch_before = launch_.launch_wall_s();
  LaunchSituation situation;
  situation.roster_complete = health_.neverHeard(peers_).empty();
  situation.unheard = health_.heardOnlyByOthers(peers_);
  situation.resolved = negotiator_.resolved();
  situation.above_settled = negotiator_.aboveSettled();
  situation.blocks_above = negotiator_.blocksAbove();
  const LaunchDecision d = launch_.decide(now_wall_s, situation);
  const auto logLaunchedWithout = [&] {
    for (VehicleId v : health_.neverHeard(peers_)) {
      if (!launched_without_.insert(v).second) continue;
      log_("warn", "vehicle " + std::to_string(v.value()) + " never heard after " +
                       fmt(now_wall_s - launch_.ready_wall_s()) +
                       " s: launching without it, keeping clear of its start " +
                       where(scenario_.vehicle(v)->start_m));
    }
  };
  // Between two moves of its launch a waiting vehicle is not yet due (kNotYet): still waiting.
  if (d != LaunchDecision::kWaitForAbove && d != LaunchDecision::kNotYet) {
    waiting_since_wall_s_.reset();
  }
  switch (d) {
    case LaunchDecision::kNotYet:
    case LaunchDecision::kHold:
      return;
    case LaunchDecision::kWaitForSilent:
      negotiation_dirty_ = true;
      return;
    case LaunchDecision::kStartHold:
      // Announced, so the others avoid it and neither wait for it nor follow its proposals.
      log_("warn", "vehicle " + std::to_string(situation.unheard->first.value()) +
                       " is heard by vehicle " + std::to_string(situation.unheard->second.value()) +
                       " but not by this one: holding until it is");
      publishHolding();
      return;
    case LaunchDecision::kHoldAndRejoin:
      if (transport_.rejoin()) {
        log_("warn", "vehicle " + std::to_string(situation.unheard->first.value()) +
                         " still unheard after " + fmt(launch_.lastRejoinWait_s()) +
                         " s: rejoined the DDS domain");
        ++rejoins_;
        republish();
      }
      return;
    case LaunchDecision::kHoldEnded:
      negotiation_dirty_ = true;
      log_("info", "every vehicle the others hear is heard here: negotiating again, launch at " +
                       core::fmtWallClock(launch_.launch_wall_s()));
      return;
    case LaunchDecision::kRelaunch:
      // Holding ranks first, so nobody flies on the assumption that this vehicle has left.
      logLaunchedWithout();
      publishHolding();
      log_("warn", "conflict still open at launch (" + openConflict(launch_before) +
                       "): holding, relaunching at " + core::fmtWallClock(launch_.launch_wall_s()));
      negotiation_dirty_ = true;
      return;
    case LaunchDecision::kWaitForAbove:
      logLaunchedWithout();
      if (launch_.launch_wall_s() != launch_before) negotiation_dirty_ = true;
      logWaitingFor(negotiator_.unsettledAbove(), now_wall_s);
      return;
    case LaunchDecision::kLate:
      log_("info", "ready " + fmt(now_wall_s - launch_before) +
                       " s after the launch time: negotiating for a launch at " +
                       core::fmtWallClock(launch_.launch_wall_s()));
      negotiation_dirty_ = true;
      return;
    case LaunchDecision::kLaunch:
      break;
  }
  logLaunchedWithout();
  phase_ = msg::Phase::kFlying;
  flight_.launch(negotiator_.rescaled(), negotiator_.base().route,
                 negotiator_.rescaledWaypointTimes(), launch_.launch_wall_s(), now_wall_s);
  publishTrajectory(flight_.curve(), msg::TrajectoryStatus::kCommitted);
  epoch_.observe(*published_);
  // The body flies from now on: the heartbeat must say so before the in-flight checks of this
  // step, which may take seconds on a loaded machine (its states showed the vehicle standing at
  // its start meanwhile, where a peer arriving at that goal then "collided" with it).
  syncBeacon();
  log_("info", "launching: stretch " + fmt(negotiator_.timing().factor) + ", delay " +
                   fmt(negotiator_.timing().delay_s) + " s, knot shift " +
                   fmt(negotiator_.timing().knot_shift_s) + " s, revision " +
                   std::to_string(revision_ - 1));
}

void Vehicle::fly(double now_wall_s) {
  if (phase_ == msg::Phase::kFlying && flight_.checkDue(now_wall_s)) {
    const std::vector<conflict::Obstruction> obstacles =
        obstacles_.obstructions(now_wall_s, clock_, world_.bounds(), world_.safetyDistance());
    const std::set<VehicleId> ahead =
        view_.aheadInFlight(peers_, flight_.curve(), flight_.path(), flight_.launch_wall_s());
    FlightThreats threats{
        {view_.inFlight(peers_, now_wall_s, false, ahead)},
        {view_.inFlight(peers_, now_wall_s, true, ahead)},
        {},
        {},
        view_.stillNeeded(peers_, now_wall_s, options_.negotiation.keep_out_margin)};
    threats.trigger.moving.insert(threats.trigger.moving.end(), obstacles.begin(), obstacles.end());
    threats.validate.moving.insert(threats.validate.moving.end(), obstacles.begin(),
                                   obstacles.end());
    try {
      for (const auto& [pid, peer] : peers_.peers()) {
        if (peer.lost) threats.lost_plans.moving.push_back(view_.trajectoryOf(peer));
      }
      if (flight_.parkedShortOfGoal(now_wall_s)) {
        threats.standing =
            negotiator_.standingRegions(threats.validate.moving, scenario_.vehicle(id_)->goal_m);
      }
      if (flight_.check(now_wall_s, threats, world_, flightPlanOptions())) {
        publishTrajectory(flight_.curve(), msg::TrajectoryStatus::kCommitted);
      }
    } catch (const std::exception& e) {
      // A replan that cannot be computed must not end the flight: keep the current trajectory.
      log_("error",
           std::string("in-flight check failed, keeping the current trajectory: ") + e.what());
    }
  }
  if (phase_ == msg::Phase::kFlying && flight_.arrivedAt(now_wall_s)) {
    phase_ = msg::Phase::kArrived;
    finished_at_wall_s_ = now_wall_s;
    log_("info", "arrived");
  }
  if (phase_ == msg::Phase::kArrived &&
      now_wall_s - finished_at_wall_s_ >= options_.final_announce_wall_s) {
    finished_ = true;
  }
}

void Vehicle::publishTrajectory(const spline::BSpline& curve, msg::TrajectoryStatus status) {
  msg::Trajectory t;
  t.vehicle = id_;
  t.revision = revision_++;
  t.launch_wall_s = launch_.launch_wall_s();
  t.path_length_m = negotiator_.hasBase() ? negotiator_.base().length_m() : 0.0;
  t.roadmap_digest = world_.digest();
  t.degree = static_cast<std::uint8_t>(curve.degree());
  t.control_points = curve.controlPoints();
  t.knots = curve.knots();
  t.start_wall_s = flight_.launched() ? flight_.launch_wall_s() : launch_.launch_wall_s();
  t.time_scale = clock_.scale();
  t.status = status;
  transport_.publishTrajectory(t);
  published_ = std::move(t);
}

void Vehicle::republish() {
  publishTrajectory(
      spline::BSpline(published_->degree, published_->control_points, published_->knots),
      published_->status);
}

void Vehicle::publishHolding() {
  publishTrajectory(spline::BSpline::constant(start()), msg::TrajectoryStatus::kHolding);
}

void Vehicle::fail(const std::string& why, double now_wall_s) {
  failure_ = why;
  const msg::Phase before = phase_;
  phase_ = msg::Phase::kFailed;
  finished_at_wall_s_ = now_wall_s;
  log_("error", "vehicle " + std::to_string(id_.value()) + " failed: " + why);
  // Others must keep away from where this vehicle now is: publish it as standing still there.
  Vec3 here = scenario_.vehicle(id_)->start_m;
  if (flight_.launched() && before == msg::Phase::kFlying) here = flight_.position(now_wall_s);
  publishTrajectory(spline::BSpline::constant(here), msg::TrajectoryStatus::kFailed);
  failed_at_ = here;
}

Vec3 Vehicle::bodyPosition(double now_s) const {
  if (phase_ == msg::Phase::kFailed) return failed_at_;
  if (flight_.launched()) return flight_.position(now_s);
  return start();
}

VehicleSummary Vehicle::summary() const {
  VehicleSummary s;
  s.revisions = revision_;
  s.stretch_factor = negotiator_.timing().factor;
  s.delay_s = negotiator_.timing().delay_s;
  s.planned_duration_s = negotiator_.hasBase() ? negotiator_.base().curve.duration() : 0.0;
  s.flown_duration_s = flight_.launched() ? flight_.curve().duration()
                                          : s.planned_duration_s * s.stretch_factor + s.delay_s;
  s.launch_time_s = launch_.launch_wall_s();
  s.relaunches = launch_.relaunches();
  s.rejoins = rejoins_;
  s.replans = flight_.replans();
  s.reroutes = reroutes_;
  s.static_obstacles = obstacles_.staticApplied();
  for (const auto& [id, peer] : peers_.peers()) s.mismatched_peers += peer.digest_mismatch;
  s.counters = peers_.counters();
  s.membership = membership_.counters();
  return s;
}

}  // namespace swarm::agent
