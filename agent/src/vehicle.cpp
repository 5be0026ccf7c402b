#include "swarm/agent/vehicle.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "swarm/env/obstacle_model.h"
#include "swarm/env/safety.h"
#include "swarm/msg/validate.h"

namespace swarm::agent {
namespace {

/// How long an arrived or failed vehicle keeps announcing its final state before it exits,
/// wall seconds.
constexpr double kArrivalAnnounceS = 1.0;
/// How far a launch moves while a scenario vehicle is still silent, wall seconds (beyond the
/// guard, so peers still negotiating adopt it).
constexpr double kSilentPeerStepS = 0.5;
/// How late after its launch time a vehicle may still start (its simulated body jumps
/// ahead by this much); beyond it the launch moves, wall seconds.
constexpr double kLateLaunchS = 0.1;
/// A mismatched peer is kept at this multiple of the separation (unknown obstacle).
constexpr double kDistrustSeparationFactor = 1.25;
/// A digest mismatch lasting longer than this is reported (shorter ones are peers applying a
/// new static obstacle a moment before or after this vehicle), wall seconds.
constexpr double kDigestGraceS = 2.0;
/// Longest linear prediction of a dynamic obstacle, simulated seconds: beyond it the obstacle
/// is assumed to stay where the prediction ends (conservative).
constexpr double kPredictionHorizonS = 60.0;
/// Obstructions that are obstacles carry this bit in their id, so they are never taken for a
/// vehicle.
constexpr std::uint32_t kObstacleIdBit = 0x80000000u;
/// A peer whose states arrive more than this off this vehicle's clock (receive − send, median)
/// has a clock offset, wall seconds; below it an offset cannot be told from delivery latency.
constexpr double kClockToleranceS = 0.5;
/// How far ahead (simulated seconds) the path of a lost peer counts as blocked beyond now, and
/// the spacing of its samples (metres; well inside the separation, so no gap lets anyone through).
constexpr double kLostLookaheadS = 10.0;
constexpr double kLostSampleSpacingM = 0.3;
/// A gap between two steps longer than this (wall seconds; the loop runs every 5 ms) is a stall
/// of this vehicle, not silence of its peers.
constexpr double kLoopStallS = 0.1;
/// How long (simulated seconds) after a lost peer's trajectory ended its path stays blocked.
constexpr double kLostGraceS = 10.0;
/// A sensed dynamic obstacle is republished at most this often, wall seconds.
constexpr double kSensePeriodS = 0.1;
/// How long (wall seconds) a vehicle holds for a peer that others hear before it rejoins the
/// domain; well beyond a normal discovery and handshake (< 2 s even under 50 % loss).
constexpr double kRejoinAfterS = 5.0;
/// A peer whose states have not listed this vehicle for this long (wall seconds) is sent its
/// trajectory again.
constexpr double kDeafRepublishS = 1.0;
/// The curve ends this close to the goal when the vehicle has arrived (not parked short of it).
constexpr double kAtGoalM = 0.05;

/// A cubic spline that stays at p: what failed and holding vehicles publish.
spline::BSpline standingStill(const Vec3& p) {
  return spline::BSpline(3, std::vector<Vec3>(4, p), {0, 0, 0, 0, 1, 1, 1, 1});
}

std::string fmt(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

}  // namespace

Vehicle::Vehicle(const config::Scenario& scenario, VehicleId id, plan::World& world,
                 Transport& transport, double boot_time_s, LogFn log,
                 std::optional<Vec3> resume_from)
    : scenario_(scenario),
      id_(id),
      world_(world),
      transport_(transport),
      log_(std::move(log)),
      peers_(id, world.digest()),
      boot_time_s_(boot_time_s),
      launch_time_s_(boot_time_s + scenario.runtime.negotiation_window_s),
      resume_from_(resume_from) {}

void Vehicle::step(double now_s) {
  if (finished_) return;
  // A stalled loop (a loaded machine) heard nothing meanwhile: not the peers' fault.
  if (last_step_s_ > 0.0 && now_s - last_step_s_ > kLoopStallS) {
    peers_.forgiveSilence(now_s - last_step_s_);
  }
  last_step_s_ = now_s;
  if (phase_ == msg::Phase::kPlanning) plan(now_s);
  ingest(now_s);
  for (const auto& [pid, peer] : peers_.peers()) {
    if (!peer.digest_mismatch) {
      reported_mismatch_.erase(pid);
    } else if (now_s - peer.mismatch_since_s > kDigestGraceS &&
               reported_mismatch_.insert(pid).second) {
      log_("error", "ROADMAP DIGEST MISMATCH: vehicle " + std::to_string(pid.value()) + " has " +
                        peer.trajectory.roadmap_digest + ", this vehicle " + world_.digest() +
                        " (different seed, config or version): treating it as an unknown "
                        "obstacle");
    }
  }
  if (phase_ == msg::Phase::kNegotiating) {
    negotiate(now_s);
    tryLaunch(now_s);
  }
  if (phase_ == msg::Phase::kFlying || phase_ == msg::Phase::kArrived) fly(now_s);
  if (phase_ == msg::Phase::kFailed) announceFailure(now_s);
  if (phase_ != msg::Phase::kFailed && phase_ != msg::Phase::kArrived &&
      now_s - boot_time_s_ > scenario_.runtime.timeout_s) {
    fail("timed out after " + fmt(scenario_.runtime.timeout_s) + " s", now_s);
  }
}

void Vehicle::plan(double now_s) {
  const config::VehicleSpec& spec = *scenario_.vehicle(id_);
  const Vec3 start = resume_from_ ? *resume_from_ : spec.start_m;
  if (resume_from_) {
    log_("info", "resuming from the body's position (" + fmt(start.x()) + ", " + fmt(start.y()) +
                     ", " + fmt(start.z()) + ")");
  }
  plan::VehiclePlan p =
      plan::planVehicle(world_, start, spec.goal_m, plan::planOptionsFor(scenario_));
  if (p.status != PlanStatus::kOk) {
    fail(std::string("planning failed: ") + std::string(toString(p.status)), now_s);
    return;
  }
  base_ = std::move(p.spline);
  base_route_ = std::move(p.waypoints);
  // The launch window counts from readiness, not start-up: building the world can take long
  // when many vehicles share a machine, and the others must still be waited for.
  ready_time_s_ = now_s;
  launch_time_s_ = now_s + scenario_.runtime.negotiation_window_s;
  base_path_ = conflict::samplePath(*base_);
  path_length_m_ = base_path_->arc_length_m.back();
  phase_ = msg::Phase::kNegotiating;
  log_("info", "vehicle " + std::to_string(id_.value()) +
                   " planned: " + std::to_string(p.waypoints.size()) + " waypoints, " +
                   fmt(path_length_m_) + " m, " + fmt(base_->duration()) +
                   " s; launch proposed at " + fmt(launch_time_s_));
  publishTrajectory(*base_, msg::TrajectoryStatus::kNegotiating);
}

void Vehicle::ingest(double now_s) {
  Inbox in = transport_.poll();
  peers_.countUndecodable(in.undecodable);
  for (const msg::Trajectory& t : in.trajectories) {
    std::string why;
    if (!peers_.offer(t, now_s, why)) {
      if (!why.empty()) {
        log_("warn",
             "dropped trajectory from vehicle " + std::to_string(t.vehicle.value()) + ": " + why);
      }
      continue;
    }
    dirty_ = true;
    flight_dirty_ = true;
    epoch_.observe(t);
    log_("debug", "trajectory of vehicle " + std::to_string(t.vehicle.value()) + " revision " +
                      std::to_string(t.revision) + ", launch " + fmt(t.launch_time_s));
    const Peer& peer = peers_.peers().at(t.vehicle);
    const double guard = scenario_.runtime.launch_guard_s;
    // A corrected clock is known only to within the tolerance: proposals that close are not
    // later (else two vehicles with skewed clocks push each other's launch forever).
    const double corr = clockCorrection(peer);
    const double proposed = t.launch_time_s + corr;
    const double deadband = corr != 0.0 ? kClockToleranceS : 0.0;
    if (phase_ == msg::Phase::kNegotiating && t.status == msg::TrajectoryStatus::kNegotiating &&
        !peer.digest_mismatch && proposed > launch_time_s_ + deadband &&
        now_s < launch_time_s_ - guard &&
        proposed - now_s <= scenario_.runtime.negotiation_window_s + guard) {
      launch_time_s_ = proposed;
      log_("info", "adopted launch " + fmt(launch_time_s_) + " from vehicle " +
                       std::to_string(t.vehicle.value()));
    }
  }
  for (const msg::VehicleState& s : in.states) {
    std::string why;
    if (!peers_.offerState(s, now_s, why)) {
      log_("warn", "dropped state from vehicle " + std::to_string(s.vehicle.value()) + ": " + why);
      continue;
    }
    const auto it = peers_.peers().find(s.vehicle);
    if (it == peers_.peers().end()) continue;
    const bool off = std::abs(it->second.clock_offset_s) > kClockToleranceS;
    if (off && reported_clock_.insert(s.vehicle).second) {
      log_("error",
           "CLOCK OFFSET: vehicle " + std::to_string(s.vehicle.value()) + "'s states arrive " +
               fmt(it->second.clock_offset_s) + " s off this clock (tolerance " +
               fmt(kClockToleranceS) +
               " s): reading its trajectories shifted by that much, at a wider separation");
      dirty_ = true;
      flight_dirty_ = true;
    } else if (!off && reported_clock_.erase(s.vehicle)) {
      log_("info", "vehicle " + std::to_string(s.vehicle.value()) + "'s clock agrees again");
      dirty_ = true;
      flight_dirty_ = true;
    }
  }
  // A peer whose states have not listed this vehicle for a while lacks its trajectory (it never
  // arrived, or the peer declared this vehicle lost under loss and waits for a newer one): send
  // it again. Shorter gaps are the normal lag between a trajectory and the next state.
  bool republish_for_deaf = false;
  for (const auto& [pid, peer] : peers_.peers()) {
    if (!published_ || !deafToMe(peer)) {
      deaf_since_s_.erase(pid);
      continue;
    }
    const double since = deaf_since_s_.emplace(pid, now_s).first->second;
    republish_for_deaf = republish_for_deaf || now_s - since >= kDeafRepublishS;
  }
  if (republish_for_deaf) {
    log_("debug", "a peer has not listed this vehicle as heard for " + fmt(kDeafRepublishS) +
                      " s: republishing");
    republish();
    deaf_since_s_.clear();
  }
  ingestObstacles(in.obstacles, now_s);
  if (scenario_.sensing.mode == config::SensingMode::kSensed) sense(now_s);
  // A lost peer heard again (partition healed, process restarted) counts as back only once a
  // trajectory of it arrives; both sides republish theirs so that happens at once.
  std::vector<VehicleId> heard = in.recovered_vehicles;
  for (const msg::VehicleState& s : in.states) heard.push_back(s.vehicle);
  for (VehicleId back : heard) {
    const auto it = peers_.peers().find(back);
    if (it == peers_.peers().end() || !it->second.lost || !heard_again_.insert(back).second) {
      continue;
    }
    log_("info", "vehicle " + std::to_string(back.value()) +
                     " is heard again: republishing this trajectory for it");
    if (published_) republish();
  }
  std::vector<VehicleId> lost_now = in.lost_vehicles;
  for (VehicleId v : peers_.silentPeers(now_s, scenario_.runtime.peer_silence_s)) {
    lost_now.push_back(v);
  }
  for (VehicleId lost : lost_now) {
    if (peers_.markLost(lost)) {
      heard_again_.erase(lost);
      dirty_ = true;
      flight_dirty_ = true;
      log_("warn", "vehicle " + std::to_string(lost.value()) +
                       " lost liveliness: keeping its last trajectory as an obstacle");
    }
  }
}

std::vector<conflict::Obstruction> Vehicle::obstructionsAbove(double now_s, std::size_t* rank,
                                                              std::size_t* ranked) {
  const double ts = scenario_.runtime.time_scale;
  std::vector<conflict::RankEntry> entries{{id_, conflict::RankTier::kNegotiating, &*base_path_}};
  for (const auto& [pid, peer] : peers_.peers()) {
    // Lost and failed vehicles cannot yield any more and flying ones will not: they rank first.
    // A mismatched peer still ranks by the shared rule (it computes the same from the same
    // trajectories), so two distrusting vehicles never both wait for each other; it is kept at
    // a wider separation.
    conflict::RankTier tier = conflict::RankTier::kNegotiating;
    if (peer.trajectory.status == msg::TrajectoryStatus::kCommitted)
      tier = conflict::RankTier::kCommitted;
    if (peer.lost || peer.trajectory.status == msg::TrajectoryStatus::kFailed ||
        peer.trajectory.status == msg::TrajectoryStatus::kHolding || deafToMe(peer)) {
      tier = conflict::RankTier::kCannotYield;
    }
    entries.push_back({pid, tier, &peer.path});
  }
  const std::vector<VehicleId> order = conflict::rankVehicles(entries, scenario_.separation_m);
  std::vector<conflict::Obstruction> higher;
  above_settled_ = true;
  for (VehicleId v : order) {
    if (v == id_) break;
    const Peer& peer = peers_.peers().at(v);
    above_settled_ = above_settled_ &&
                     (peer.lost || peer.trajectory.status != msg::TrajectoryStatus::kNegotiating);
    const double corr = clockCorrection(peer);
    const bool distrust = peer.digest_mismatch || peer.lost || corr != 0.0;
    // On this vehicle's simulated clock, whatever time scale the peer runs.
    const double to_mine = ts / peer.trajectory.time_scale;
    const double sep = scenario_.separation_m * (distrust ? kDistrustSeparationFactor : 1.0);
    higher.push_back(
        conflict::makeObstruction(v, peer.curve.scaledInTime(peer.curve.tBegin(), to_mine),
                                  (peer.trajectory.start_time_s + corr) * ts, sep));
    if (peer.lost) {
      for (conflict::Obstruction& o : lostPeerRegion(peer, now_s)) higher.push_back(std::move(o));
    }
  }
  *rank = higher.size() + 1;
  *ranked = order.size();
  return higher;
}

void Vehicle::negotiate(double now_s) {
  if (!dirty_ || waiting_to_hear_) return;
  dirty_ = false;
  std::size_t rank = 0, ranked = 0;
  std::vector<conflict::Obstruction> higher;
  for (const conflict::Obstruction& o : obstructionsAbove(now_s, &rank, &ranked)) {
    higher.push_back(conflict::clippedFrom(o, now_s * scenario_.runtime.time_scale));
  }
  for (conflict::Obstruction& o : obstacleObstructions(now_s)) higher.push_back(std::move(o));
  for (conflict::Obstruction& o : unheardStarts(now_s)) higher.push_back(std::move(o));
  const double start = launch_time_s_ * scenario_.runtime.time_scale;
  if (published_ && now_s >= launch_time_s_ - scenario_.runtime.launch_guard_s) {
    // Inside the guard the published trajectory stands, as others may already rely on it: it
    // either still passes everyone ranked above, or this vehicle relaunches later.
    const spline::BSpline mine = timing_.apply(*base_);
    resolved_ = !conflict::firstConflict(conflict::makeTimedCurve(mine, start), higher);
    log_("debug", "checked frozen trajectory: rank " + std::to_string(rank) + " of " +
                      std::to_string(ranked) + (resolved_ ? ", clear" : ", in conflict"));
    return;
  }
  conflict::RescaleOptions ro;
  ro.max_delay_s = scenario_.runtime.max_delay_s;
  const conflict::RescaleResult r = conflict::rescaleToPassAfter(*base_, start, higher, ro);
  log_("debug", "negotiated: rank " + std::to_string(rank) + " of " + std::to_string(ranked) +
                    ", stretch " + fmt(r.factor) + ", delay " + fmt(r.delay_s) +
                    (r.resolved ? "" : ", unresolved"));
  resolved_ = r.resolved;
  if (!r.resolved) {
    log_("warn", "cannot yet pass vehicle " +
                     (r.blocker ? std::to_string(r.blocker->value()) : std::string("?")) +
                     " by time scaling; will relaunch later if still blocked at launch");
  }
  const bool changed = r.factor != timing_.factor || r.delay_s != timing_.delay_s || !published_ ||
                       published_->launch_time_s != launch_time_s_;
  timing_ = r;
  if (changed) {
    publishTrajectory(timing_.apply(*base_), msg::TrajectoryStatus::kNegotiating);
  }
}

void Vehicle::tryLaunch(double now_s) {
  // The heartbeat goes on while the vehicle waits at its start, whatever it waits for.
  publishStateIfDue(now_s, base_->eval(base_->tBegin()), Vec3::Zero(), 0.0);
  if (now_s < launch_time_s_) return;
  std::size_t known = 1;
  for (const config::VehicleSpec& v : scenario_.vehicles) known += peers_.peers().count(v.id);
  const double wait_until =
      ready_time_s_ + scenario_.runtime.negotiation_window_s + scenario_.runtime.peer_wait_s;
  if (known < scenario_.vehicles.size() && now_s < wait_until) {
    // Someone of the scenario is still silent: a plan made without it may be unsafe. Propose a
    // slightly later launch (peers still negotiating adopt it) until it shows up or time is up.
    launch_time_s_ = now_s + scenario_.runtime.launch_guard_s + kSilentPeerStepS;
    dirty_ = true;
    return;
  }
  if (const auto missing = heardOnlyByOthers()) {
    // Alive (a peer holds its trajectory) but unheard here: its plan is unknown and it cannot
    // yield to this vehicle, so flying now would be blind. Hold at the start (announced, so the
    // others avoid it and do not wait for it or follow its launch proposals) until it is heard.
    if (!waiting_to_hear_) {
      waiting_to_hear_ = true;
      waiting_since_s_ = now_s;
      log_("warn", "vehicle " + std::to_string(missing->first.value()) + " is heard by vehicle " +
                       std::to_string(missing->second.value()) +
                       " but not by this one: holding until it is");
      publishTrajectory(standingStill(base_->eval(base_->tBegin())),
                        msg::TrajectoryStatus::kHolding);
    }
    // A discovery or handshake that never completed (seen with Fast DDS 2.9 Security) is not
    // retried by the middleware: join again as a new participant. Of a pair that cannot hear
    // each other the higher id rejoins first; the lower later, in case the other is not waiting.
    // Each further attempt waits twice as long, so a slow discovery is not restarted in a loop.
    const double after = (missing->first < id_ ? kRejoinAfterS : 2.0 * kRejoinAfterS) *
                         std::pow(2.0, rejoin_attempts_);
    if (now_s - waiting_since_s_ >= after) {
      waiting_since_s_ = now_s;
      ++rejoin_attempts_;
      if (transport_.rejoin()) {
        log_("warn", "vehicle " + std::to_string(missing->first.value()) + " still unheard after " +
                         fmt(after) + " s: rejoined the DDS domain");
        ++rejoins_;
        republish();
      }
    }
    return;
  }
  if (waiting_to_hear_) {
    waiting_to_hear_ = false;
    rejoin_attempts_ = 0;
    launch_time_s_ = now_s + scenario_.runtime.negotiation_window_s;
    dirty_ = true;
    log_("info", "every vehicle the others hear is heard here: negotiating again, launch at " +
                     fmt(launch_time_s_));
    return;
  }
  for (const config::VehicleSpec& v : scenario_.vehicles) {
    if (v.id == id_ || peers_.peers().count(v.id) != 0 || !reported_unheard_.insert(v.id).second) {
      continue;
    }
    log_("warn", "vehicle " + std::to_string(v.id.value()) + " never heard after " +
                     fmt(now_s - ready_time_s_) +
                     " s: launching without it, keeping clear of its start (" + fmt(v.start_m.x()) +
                     ", " + fmt(v.start_m.y()) + ", " + fmt(v.start_m.z()) + ")");
  }
  if (!resolved_) {
    // Holding is announced as a stationary trajectory that ranks first, so nobody flies on the
    // assumption that this vehicle has left; it then negotiates again for a later launch.
    ++relaunches_;
    publishTrajectory(standingStill(base_->eval(base_->tBegin())), msg::TrajectoryStatus::kHolding);
    launch_time_s_ = now_s + scenario_.runtime.negotiation_window_s;
    log_("warn", "conflict still open at launch: holding, relaunching at " + fmt(launch_time_s_));
    dirty_ = true;
    return;
  }
  if (!above_settled_) {
    // Someone ranked above has not committed yet: never fly on a plan that may still change.
    if (now_s - launch_time_s_ > kLateLaunchS) {
      launch_time_s_ = now_s + scenario_.runtime.launch_guard_s + kSilentPeerStepS;
      dirty_ = true;
    }
    return;
  }
  phase_ = msg::Phase::kFlying;
  std::vector<double> times = plan::waypointTimes(*base_);
  for (double& t : times)
    t = base_->tBegin() + timing_.factor * (t - base_->tBegin()) + timing_.delay_s;
  setFlight(timing_.apply(*base_), base_route_, times);
  next_check_s_ = now_s + scenario_.runtime.check_period_s;
  publishTrajectory(*flight_, msg::TrajectoryStatus::kCommitted);
  epoch_.observe(*published_);
  log_("info", "launching: stretch " + fmt(timing_.factor) + ", delay " + fmt(timing_.delay_s) +
                   " s, revision " + std::to_string(revision_));
}

void Vehicle::fly(double now_s) {
  if (phase_ == msg::Phase::kFlying && (flight_dirty_ || now_s >= next_check_s_)) {
    flight_dirty_ = false;
    next_check_s_ = now_s + scenario_.runtime.check_period_s;
    try {
      checkFlight(now_s);
    } catch (const std::exception& e) {
      // A replan that cannot be computed must not end the flight: keep the current trajectory.
      log_("error",
           std::string("in-flight check failed, keeping the current trajectory: ") + e.what());
    }
  }
  const spline::BSpline& curve = *flight_;
  const double t = (now_s - launch_time_s_) * scenario_.runtime.time_scale;
  const bool at_goal =
      (curve.eval(curve.tEnd()) - scenario_.vehicle(id_)->goal_m).norm() < kAtGoalM;
  if (phase_ == msg::Phase::kFlying && t >= curve.tEnd() && at_goal) {
    phase_ = msg::Phase::kArrived;
    arrived_at_s_ = now_s;
    next_state_s_ = now_s;
    log_("info", "arrived");
  }
  const double tc = std::min(t, curve.tEnd());
  const Vec3 v = phase_ == msg::Phase::kArrived
                     ? Vec3::Zero()
                     : Vec3(curve.derivative(tc, 1) * scenario_.runtime.time_scale);
  publishStateIfDue(now_s, curve.eval(tc), v, tc);
  if (phase_ == msg::Phase::kArrived && now_s - arrived_at_s_ >= kArrivalAnnounceS) {
    finished_ = true;
  }
}

void Vehicle::publishTrajectory(const spline::BSpline& curve, msg::TrajectoryStatus status) {
  msg::Trajectory t;
  t.vehicle = id_;
  t.revision = revision_++;
  t.launch_time_s = launch_time_s_;
  t.path_length_m = path_length_m_;
  t.roadmap_digest = world_.digest();
  t.degree = static_cast<std::uint8_t>(curve.degree());
  t.control_points = curve.controlPoints();
  t.knots = curve.knots();
  t.start_time_s = launch_time_s_;
  t.time_scale = scenario_.runtime.time_scale;
  t.status = status;
  transport_.publishTrajectory(t);
  published_ = std::move(t);
}

void Vehicle::publishStateIfDue(double now_s, const Vec3& p, const Vec3& v, double sim_time_s) {
  if (now_s < next_state_s_) return;
  next_state_s_ = now_s + 1.0 / scenario_.runtime.state_rate_hz;
  msg::VehicleState s;
  s.vehicle = id_;
  s.time_s = now_s;
  s.sim_time_s = sim_time_s;
  s.position_m = p;
  s.velocity_mps = v;
  s.phase = phase_;
  s.revision = published_ ? published_->revision : 0;
  // Finished peers are left out: a process that has arrived or failed leaves the domain, so a
  // vehicle joining later can never hear it and must not wait for it.
  for (const auto& [pid, peer] : peers_.peers()) {
    const bool finished =
        peer.trajectory.status == msg::TrajectoryStatus::kFailed || peer.saidFinished();
    if (!peer.lost && !finished) s.heard.push_back(pid);
  }
  transport_.publishState(s);
}

void Vehicle::announceFailure(double now_s) {
  publishStateIfDue(now_s, failed_at_, Vec3::Zero(), 0.0);
  if (now_s - failed_time_s_ >= kArrivalAnnounceS) finished_ = true;
}

void Vehicle::fail(const std::string& why, double now_s) {
  failure_ = why;
  const msg::Phase before = phase_;
  phase_ = msg::Phase::kFailed;
  failed_time_s_ = now_s;
  log_("error", "vehicle " + std::to_string(id_.value()) + " failed: " + why);
  // Others must keep away from where this vehicle now is: publish it as standing still there.
  Vec3 here = scenario_.vehicle(id_)->start_m;
  if (flight_ && before == msg::Phase::kFlying) {
    here = flight_->eval((now_s - launch_time_s_) * scenario_.runtime.time_scale);
  }
  publishTrajectory(standingStill(here), msg::TrajectoryStatus::kFailed);
  failed_at_ = here;
  next_state_s_ = 0.0;
}

std::vector<conflict::Obstruction> Vehicle::lostPeerRegion(const Peer& peer, double now_s) const {
  const double ts = scenario_.runtime.time_scale;
  const double corr = clockCorrection(peer);
  const double sep = scenario_.separation_m * kDistrustSeparationFactor;
  const VehicleId pid = peer.trajectory.vehicle;
  const spline::BSpline curve =
      peer.curve.scaledInTime(peer.curve.tBegin(), ts / peer.trajectory.time_scale);
  const double start = (peer.trajectory.start_time_s + corr) * ts;
  const double last_heard = peer.state ? (peer.state->time_s + corr) * ts : now_s * ts;
  std::vector<conflict::Obstruction> out;
  if (peer.state) {
    out.push_back(
        conflict::makeObstruction(pid, standingStill(peer.state->position_m), now_s * ts, sep));
  }
  // Unheard, it may have stopped or slowed anywhere on its path since it was last heard of: every
  // point it could have reached by now plus the look-ahead is blocked, at all times — until its
  // trajectory has ended by a grace period: by then it has either arrived (it stays at its goal,
  // the end of its trajectory) or crashed (it stays where it was last heard of), and blocking its
  // whole path for ever would leave everyone who must cross it parked.
  if (now_s * ts - start > curve.tEnd() + kLostGraceS) return out;
  const double from = std::clamp(last_heard - start, curve.tBegin(), curve.tEnd());
  const double to = std::clamp(now_s * ts + kLostLookaheadS - start, from, curve.tEnd());
  const double step = kLostSampleSpacingM / std::max(curve.derivativeCurve().hullNormBound(), 1e-3);
  for (double t = from; t <= to; t += step) {
    out.push_back(conflict::makeObstruction(pid, standingStill(curve.eval(t)), now_s * ts, sep));
  }
  return out;
}

double Vehicle::clockCorrection(const Peer& peer) const {
  return std::abs(peer.clock_offset_s) > kClockToleranceS ? peer.clock_offset_s : 0.0;
}

Vec3 Vehicle::bodyPosition(double now_s) const {
  if (phase_ == msg::Phase::kFailed) return failed_at_;
  if (flight_) {
    return flight_->eval(
        std::min((now_s - launch_time_s_) * scenario_.runtime.time_scale, flight_->tEnd()));
  }
  return resume_from_ ? *resume_from_ : scenario_.vehicle(id_)->start_m;
}

void Vehicle::setFlight(spline::BSpline curve, std::vector<Vec3> route, std::vector<double> times) {
  flight_ = std::move(curve);
  route_ = std::move(route);
  route_times_ = std::move(times);
}

void Vehicle::ingestObstacles(const std::vector<msg::Obstacle>& obstacles, double now_s) {
  bool world_changed = false;
  for (const msg::Obstacle& o : obstacles) {
    if (const std::string why = msg::validateObstacle(o); !why.empty()) {
      log_("warn", "dropped obstacle " + std::to_string(o.id) + ": " + why);
      continue;
    }
    if (o.kind == msg::ObstacleKind::kDynamic) {
      auto it = dynamic_.find(o.id);
      if (it != dynamic_.end() && it->second.observed_time_s >= o.observed_time_s) continue;
      if (it == dynamic_.end() && !o.withdrawn) {
        log_("info", "dynamic obstacle " + std::to_string(o.id) + " seen at (" +
                         fmt(o.position_m.x()) + ", " + fmt(o.position_m.y()) + ", " +
                         fmt(o.position_m.z()) + ")");
      }
      dynamic_[o.id] = o;
      flight_dirty_ = true;
      dirty_ = true;
      continue;
    }
    // A static obstacle is new map content: applied once, and kept even when withdrawn (the
    // roadmap update is monotone so every vehicle ends with the same roadmap in any order).
    if (o.withdrawn || !applied_static_.insert(o.id).second) continue;
    world_.applyStaticObstacle(env::shapeAt(o, o.position_m));
    peers_.addOwnDigest(world_.digest(), now_s);
    world_changed = true;
    log_("info", "static obstacle " + std::to_string(o.id) + " applied: roadmap digest now " +
                     world_.digest());
  }
  if (!world_changed) return;
  dirty_ = true;
  flight_dirty_ = true;
  if (phase_ == msg::Phase::kNegotiating && base_) {
    const plan::PlanOptions opts = plan::planOptionsFor(scenario_);
    if (!plan::curveFree(*base_, {base_->tBegin(), base_->tEnd()}, world_.map(),
                         world_.safetyDistance(), opts.curve_check_tolerance_m)) {
      replanBeforeLaunch(now_s);
      return;
    }
  }
  // Announce the new digest (same curve) so every peer can verify the roadmaps still agree.
  if (published_) republish();
}

void Vehicle::republish() {
  publishTrajectory(
      spline::BSpline(published_->degree, published_->control_points, published_->knots),
      published_->status);
}

void Vehicle::replanBeforeLaunch(double now_s) {
  const config::VehicleSpec& spec = *scenario_.vehicle(id_);
  plan::VehiclePlan p =
      plan::planVehicle(world_, spec.start_m, spec.goal_m, plan::planOptionsFor(scenario_));
  if (p.status != PlanStatus::kOk) {
    fail(std::string("replanning around a new obstacle failed: ") + std::string(toString(p.status)),
         now_s);
    return;
  }
  base_ = std::move(p.spline);
  base_route_ = std::move(p.waypoints);
  base_path_ = conflict::samplePath(*base_);
  path_length_m_ = base_path_->arc_length_m.back();
  timing_ = {};
  log_("info", "replanned before launch around a new obstacle: " + fmt(path_length_m_) + " m");
  publishTrajectory(*base_, msg::TrajectoryStatus::kNegotiating);
}

void Vehicle::sense(double now_s) {
  const std::optional<double> epoch = epoch_.wallTime_s();
  if (!epoch) return;
  const double ts = scenario_.runtime.time_scale;
  const Vec3 here = bodyPosition(now_s);
  std::vector<msg::Obstacle> seen;
  for (const config::ScriptedObstacle& o : scenario_.scripted_obstacles) {
    const std::optional<msg::Obstacle> m = env::observe(o, *epoch, now_s, ts);
    if (!m || m->withdrawn) continue;
    if (env::distanceAt(*m, here, now_s, ts) > scenario_.sensing.range_m) continue;
    auto it = sensed_at_s_.find(o.id);
    const bool due = it == sensed_at_s_.end() || (o.dynamic && now_s - it->second >= kSensePeriodS);
    if (!due) continue;
    if (it == sensed_at_s_.end()) {
      log_("info", "sensed obstacle " + std::to_string(o.id) + " within " +
                       fmt(scenario_.sensing.range_m) + " m");
    }
    sensed_at_s_[o.id] = now_s;
    transport_.publishObstacle(*m);
    seen.push_back(*m);
  }
  ingestObstacles(seen, now_s);
}

std::vector<conflict::Obstruction> Vehicle::obstacleObstructions(double now_s) const {
  const double ts = scenario_.runtime.time_scale;
  const double d_safe = world_.safetyDistance();
  const Bounds& b = world_.bounds();
  std::vector<conflict::Obstruction> out;
  for (const auto& [oid, o] : dynamic_) {
    if (o.withdrawn) continue;
    if (o.lifetime_s > 0.0 && now_s > o.observed_time_s + o.lifetime_s) continue;
    const Vec3 p0 = env::boundingCentre(o, env::predictedPosition(o, now_s, ts));
    const double r = env::boundingRadius(o);
    // Predict until it has left the world (plus its size) or the horizon ends.
    double horizon = kPredictionHorizonS;
    for (int d = 0; d < 3; ++d) {
      const double v = o.velocity_mps[d];
      if (v > 0.0) horizon = std::min(horizon, (b.max_m[d] + r - p0[d]) / v);
      if (v < 0.0) horizon = std::min(horizon, (b.min_m[d] - r - p0[d]) / v);
    }
    horizon = std::max(horizon, 1e-3);
    if (o.lifetime_s > 0.0) {
      horizon = std::min(horizon, std::max(1e-3, (o.observed_time_s + o.lifetime_s - now_s) * ts));
    }
    spline::BSpline line(1, {p0, Vec3(p0 + o.velocity_mps * horizon)}, {0, 0, horizon, horizon});
    out.push_back(conflict::makeObstruction(VehicleId(kObstacleIdBit | oid), std::move(line),
                                            now_s * ts, r + d_safe));
  }
  return out;
}

std::vector<conflict::Obstruction> Vehicle::peerObstructions(double now_s, bool all) const {
  const double ts = scenario_.runtime.time_scale;
  std::vector<conflict::Obstruction> out;
  for (const auto& [pid, peer] : peers_.peers()) {
    const msg::TrajectoryStatus st = peer.trajectory.status;
    const bool deaf = deafToMe(peer);
    const bool cannot_yield = peer.lost || st == msg::TrajectoryStatus::kFailed ||
                              st == msg::TrajectoryStatus::kHolding || deaf;
    const double corr = clockCorrection(peer);
    const double sep =
        scenario_.separation_m *
        (peer.digest_mismatch || peer.lost || corr != 0.0 ? kDistrustSeparationFactor : 1.0);
    const double to_mine = ts / peer.trajectory.time_scale;
    const spline::BSpline curve = peer.curve.scaledInTime(peer.curve.tBegin(), to_mine);
    if (st == msg::TrajectoryStatus::kNegotiating && !peer.lost) {
      // Waiting at its start until it launches, and it will give way to flying vehicles — unless
      // it cannot hear this one: then it may fly what it published, at its launch time.
      out.push_back(conflict::makeObstruction(pid, standingStill(curve.eval(curve.tBegin())),
                                              now_s * ts, sep));
      if (deaf) {
        out.push_back(
            conflict::makeObstruction(pid, curve, (peer.trajectory.start_time_s + corr) * ts, sep));
      }
      continue;
    }
    if (cannot_yield || all || pid < id_) {
      out.push_back(
          conflict::makeObstruction(pid, curve, (peer.trajectory.start_time_s + corr) * ts, sep));
    }
    if (peer.lost) {
      for (conflict::Obstruction& o : lostPeerRegion(peer, now_s)) out.push_back(std::move(o));
    }
  }
  for (conflict::Obstruction& o : unheardStarts(now_s)) out.push_back(std::move(o));
  return out;
}

bool Vehicle::deafToMe(const Peer& peer) const {
  return peer.state && !peer.lost &&
         !std::binary_search(peer.state->heard.begin(), peer.state->heard.end(), id_);
}

std::optional<std::pair<VehicleId, VehicleId>> Vehicle::heardOnlyByOthers() const {
  for (const auto& [pid, peer] : peers_.peers()) {
    if (peer.lost || !peer.state) continue;
    for (VehicleId v : peer.state->heard) {
      if (v == id_ || scenario_.vehicle(v) == nullptr) continue;
      // A lost peer's last trajectory is known (and avoided conservatively); only a plan never
      // received is blind.
      if (peers_.peers().count(v) == 0) return std::make_pair(v, pid);
    }
  }
  return std::nullopt;
}

std::vector<conflict::Obstruction> Vehicle::unheardStarts(double now_s) const {
  const double sep = scenario_.separation_m * kDistrustSeparationFactor;
  std::vector<conflict::Obstruction> out;
  for (const config::VehicleSpec& v : scenario_.vehicles) {
    if (v.id == id_ || peers_.peers().count(v.id) != 0) continue;
    out.push_back(conflict::makeObstruction(v.id, standingStill(v.start_m),
                                            now_s * scenario_.runtime.time_scale, sep));
  }
  return out;
}

void Vehicle::checkFlight(double now_s) {
  const double ts = scenario_.runtime.time_scale;
  const double t_rel = (now_s - launch_time_s_) * ts;
  const double start_sim = launch_time_s_ * ts;
  const plan::PlanOptions opts = plan::planOptionsFor(scenario_);
  const std::vector<conflict::Obstruction> obstacles = obstacleObstructions(now_s);
  plan::Threats trigger{peerObstructions(now_s, false)};
  plan::Threats validate{peerObstructions(now_s, true)};
  trigger.moving.insert(trigger.moving.end(), obstacles.begin(), obstacles.end());
  validate.moving.insert(validate.moving.end(), obstacles.begin(), obstacles.end());
  plan::ReplanInput in;
  in.current = &*flight_;
  in.start_sim_s = start_sim;
  in.splice_time_s = t_rel + scenario_.runtime.replan_delay_s * ts;
  in.route = route_;
  in.route_times = route_times_;
  in.goal_m = scenario_.vehicle(id_)->goal_m;
  const bool parked =
      t_rel >= flight_->tEnd() && (flight_->eval(flight_->tEnd()) - in.goal_m).norm() >= kAtGoalM;
  const plan::WorldValidity validity(world_, opts);
  const bool blocked = plan::routeBlocked(in, validity);
  std::string why = blocked ? "new static obstacle on the route" : "";
  const bool clear =
      !blocked && plan::trajectoryClear(*flight_, start_sim, t_rel, trigger, validity, &why);
  if (clear && !parked) return;
  plan::ReplanResult result;
  if (clear) {
    result = plan::resumeToGoal(in, validate, validity, opts, replan_options_);
    why = "parked short of the goal";
  } else if (blocked) {
    result = plan::avoidStatic(in, validate, validity, opts, replan_options_);
  } else {
    result = plan::avoidMoving(in, validate, validity, opts, replan_options_);
  }
  if (!result.ok() && !parked) {
    // Nothing is clear: brake on the path if that meets the conflict later than flying on.
    plan::ReplanResult stop = plan::stopOnPath(in, validity, opts, replan_options_);
    const double now_conflict =
        plan::firstConflictTime(*flight_, start_sim, in.splice_time_s, validate, validity);
    if (stop.ok() && plan::firstConflictTime(stop.replan.curve, start_sim, in.splice_time_s,
                                             validate, validity) > now_conflict) {
      stop.replan.note = "nothing clear, braking";
      result = std::move(stop);
    } else {
      log_("warn", "no clear trajectory from the splice (" + why + ": " +
                       plan::toString(result.status) + "); keeping the current one");
    }
  }
  if (!result.ok()) return;
  plan::Replan* r = &result.replan;
  setFlight(std::move(r->curve), std::move(r->route), std::move(r->route_times));
  ++replans_;
  publishTrajectory(*flight_, msg::TrajectoryStatus::kCommitted);
  log_("info", std::string("replanned in flight (") + plan::toString(r->kind) +
                   (r->note.empty() ? "" : ", " + r->note) + ") because of " + why +
                   ": splice at " + fmt(r->splice_time_s) + " s, arrival at " +
                   fmt(flight_->tEnd()) + " s, revision " + std::to_string(revision_ - 1));
}

VehicleSummary Vehicle::summary() const {
  VehicleSummary s;
  s.revisions = revision_;
  s.stretch_factor = timing_.factor;
  s.delay_s = timing_.delay_s;
  s.planned_duration_s = base_ ? base_->duration() : 0.0;
  s.flown_duration_s =
      flight_ ? flight_->duration() : s.planned_duration_s * timing_.factor + timing_.delay_s;
  s.launch_time_s = launch_time_s_;
  s.relaunches = relaunches_;
  s.rejoins = rejoins_;
  s.replans = replans_;
  s.static_obstacles = applied_static_.size();
  for (const auto& [id, peer] : peers_.peers()) s.mismatched_peers += peer.digest_mismatch;
  s.counters = peers_.counters();
  return s;
}

}  // namespace swarm::agent
