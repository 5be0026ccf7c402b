#include "swarm/agent/negotiator.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "swarm/agent/obstacle_tracker.h"
#include "swarm/core/format.h"
#include "swarm/plan/replan.h"

namespace swarm::agent {

namespace {

/// An obstacle predicted slower than this (simulated m/s) stands still: a re-route passes it.
constexpr double kStandingSpeedMps = 0.05;
/// A region whose centre lies this fraction of its radius from a known one of at least its size
/// is the same region (a parked stranger's reported position jitters; the margin covers it).
constexpr double kSameRegionFraction = 0.1;

/// A dynamic obstacle or a stranger's motion (ObstacleTracker, Membership), not a member.
bool isObstacle(const conflict::Obstruction& o) { return (o.id.value() & kObstacleIdBit) != 0; }

/// Whether a sample of the path lies within distance_m of p.
bool passesNear(const conflict::PathSamples& path, const Vec3& p, double distance_m) {
  return std::any_of(path.points.begin(), path.points.end(),
                     [&](const Vec3& q) { return (q - p).norm() < distance_m; });
}

}  // namespace

void NegotiatorOptions::validate() const {
  const auto positive = [](double v, const char* name) {
    if (!(v > 0.0) || !std::isfinite(v)) {
      throw std::invalid_argument(std::string("negotiation.") + name + " must be positive (" +
                                  core::fmt(v) + ")");
    }
  };
  positive(separation_m, "separation_m");
  if (!(keep_out_margin >= 1.0) || !std::isfinite(keep_out_margin)) {
    throw std::invalid_argument("negotiation.keep_out_margin must be at least 1 (" +
                                core::fmt(keep_out_margin) + ")");
  }
  positive(detour_wait_fraction, "detour_wait_fraction");
  positive(detour_gain_fraction, "detour_gain_fraction");
  positive(rescale_step_s, "rescale_step_s");
  if (!(max_delay_sim_s >= 0.0) || !std::isfinite(max_delay_sim_s)) {
    throw std::invalid_argument("negotiation.max_delay_sim_s must be finite and not negative (" +
                                core::fmt(max_delay_sim_s) + ")");
  }
}

Negotiator::Negotiator(NegotiatorOptions options, VehicleId self,
                       std::function<bool(const spline::BSpline&)> admissible)
    : options_(options), self_(self), admissible_(std::move(admissible)) {
  options_.validate();
}

conflict::RescaleOptions Negotiator::rescaleOptions() const {
  conflict::RescaleOptions ro;
  ro.mode = options_.rescaling;
  ro.max_delay_s = options_.max_delay_sim_s;
  ro.thesis_step_s = options_.rescale_step_s;
  ro.admissible = admissible_;
  return ro;
}

void Negotiator::setBase(spline::BSpline curve, std::vector<Vec3> route,
                         std::vector<double> route_times) {
  conflict::PathSamples path = conflict::samplePath(curve);
  base_ = BasePlan{std::move(curve), std::move(route), std::move(route_times), std::move(path)};
  timing_ = {};
  resolved_ = false;
  last_inputs_.reset();
  meets_.clear();
}

std::vector<conflict::Obstruction> Negotiator::obstructionsAbove(
    const PeerTable& peers, const PeerHealth& health, const PeerObstructions& view,
    double now_wall_s, PeerObstructions::Viewer viewer, NegotiationRound* round) {
  std::vector<conflict::RankEntry> entries{{self_, conflict::RankTier::kNegotiating, &base_->path}};
  for (const auto& [pid, peer] : peers.peers()) {
    // Lost and failed vehicles cannot yield any more and flying ones will not: they rank first.
    // A mismatched peer still ranks by the shared rule (it computes the same from the same
    // trajectories), so two distrusting vehicles never both wait for each other.
    conflict::RankTier tier = conflict::RankTier::kNegotiating;
    if (peer.trajectory.status == msg::TrajectoryStatus::kCommitted) {
      tier = conflict::RankTier::kCommitted;
    }
    if (health.cannotYield(peer)) tier = conflict::RankTier::kCannotYield;
    entries.push_back({pid, tier, &peer.path});
  }
  const std::vector<VehicleId> order =
      conflict::rankVehicles(entries, options_.separation_m, &pair_cache_);
  std::vector<conflict::Obstruction> higher;
  above_settled_ = true;
  unsettled_above_.reset();
  blocks_above_ = false;
  round->rank = 1;
  round->ranked = order.size();
  const double now_sim_s = view.clock().toSim_s(now_wall_s);
  bool below = false;
  for (VehicleId v : order) {
    if (v == self_) {
      below = true;
      continue;
    }
    if (below) {
      // A peer ranked below gives way in time, but while it waits it stands at its start, and
      // about to launch it no longer changes (PeerObstructions::waiting): the in-flight check
      // sees its start from the first step after launch, so the launch must too. Without this a
      // vehicle launched past a start it had not kept clear of and braked at once (swarm64:
      // slowed 3x right after launch, arriving 40 s late).
      // Its start binds until its launch time, so that time is an input too.
      const Peer& peer = peers.peers().at(v);
      const bool launching = view.launching(peer, now_wall_s);
      round->inputs.insert(round->inputs.end(),
                           {-static_cast<double>(v.value()),
                            launching ? static_cast<double>(peer.trajectory.revision) : -1.0,
                            peer.trajectory.launch_wall_s + health.clockCorrection_s(peer)});
      for (const conflict::Obstruction& o : view.waiting(peer, now_wall_s, viewer)) {
        higher.push_back(conflict::clippedFrom(o, now_sim_s));
      }
      continue;
    }
    ++round->rank;
    const Peer& peer = peers.peers().at(v);
    const bool settled = peer.lost || peer.trajectory.status != msg::TrajectoryStatus::kNegotiating;
    const double separation = health.separationFrom(peer, options_.separation_m, 1.0);
    if (!settled && meets(v, peer)) {
      if (above_settled_) {
        above_settled_ = false;
        unsettled_above_ = v;
      }
      blocks_above_ = blocks_above_ || passesNear(peer.path, base_->path.points.front(),
                                                  separation * options_.keep_out_margin);
    }
    round->inputs.insert(
        round->inputs.end(),
        {static_cast<double>(v.value()), static_cast<double>(peer.trajectory.revision),
         peer.lost ? 1.0 : 0.0, health.clockCorrection_s(peer), separation});
    // A lost peer's region grows with time: recompute whenever one is above.
    if (peer.lost) round->inputs.push_back(now_wall_s);
    for (const conflict::Obstruction& o : view.of(peer, now_wall_s)) {
      higher.push_back(conflict::clippedFrom(o, now_sim_s));
    }
  }
  return higher;
}

bool Negotiator::meets(VehicleId id, const Peer& peer) {
  auto cached = meets_.find(id);
  if (cached == meets_.end() || cached->second.first != peer.trajectory.revision) {
    const bool m =
        conflict::pairPriority(self_, base_->path, id, peer.path, options_.separation_m).meets;
    cached = meets_.insert_or_assign(id, std::make_pair(peer.trajectory.revision, m)).first;
  }
  return cached->second.second;
}

NegotiationRound Negotiator::rescale(const std::vector<conflict::Obstruction>& obstructions,
                                     double launch_sim_s, NegotiationRound round) {
  if (last_inputs_ && *last_inputs_ == round.inputs) {
    round.skipped = true;
    return round;
  }
  last_inputs_ = round.inputs;
  frozen_conflict_.reset();
  const conflict::RescaleResult r =
      conflict::rescaleToPassAfter(base_->curve, launch_sim_s, obstructions, rescaleOptions());
  round.changed = !r.sameTimingAs(timing_);
  resolved_ = r.resolved;
  timing_ = r;
  return round;
}

std::vector<roadmap::KeepOut> Negotiator::standingRegions(
    const std::vector<conflict::Obstruction>& obstructions, const Vec3& goal) const {
  std::vector<roadmap::KeepOut> out;
  for (const conflict::Obstruction& o : obstructions) {
    // Moving obstacles move on (their prediction ends at the world's edge or a horizon); one that
    // stands still, such as a stranger parked on the path, stays where it is while it is seen.
    if (isObstacle(o) && o.speed_bound_mps >= kStandingSpeedMps) continue;
    // A waiting peer's start binds only until its launch time: it stands there for a while.
    if (std::isfinite(o.binds_until_sim_s)) continue;
    const roadmap::KeepOut k{o.curve.eval(o.curve.tEnd()), o.required_m * options_.keep_out_margin};
    // A region around the start stays in: the route may leave it, never go deeper into it
    // (roadmap::entersKeepOut), so a vehicle that starts beside another's goal leaves it the
    // way that keeps its distance once that one has parked there.
    if ((k.centre_m - goal).norm() < k.radius_m) continue;
    out.push_back(k);
  }
  return out;
}

std::vector<roadmap::KeepOut> Negotiator::onBasePath(
    const std::vector<roadmap::KeepOut>& regions) const {
  std::vector<roadmap::KeepOut> out;
  for (const roadmap::KeepOut& k : regions) {
    if (passesNear(base_->path, k.centre_m, k.radius_m)) out.push_back(k);
  }
  return out;
}

const conflict::Obstruction* Negotiator::pathOf(
    const std::vector<conflict::Obstruction>& obstructions, VehicleId blocker) {
  const conflict::Obstruction* path = nullptr;
  for (const conflict::Obstruction& o : obstructions) {
    // An obstacle's prediction is a line to the world's edge, not a path it will fly.
    if (o.id == blocker && !isObstacle(o) && o.curve.duration() > 0.0 && o.speed_bound_mps > 0.0 &&
        (!path || o.curve.duration() > path->curve.duration())) {
      path = &o;
    }
  }
  return path;
}

std::vector<roadmap::KeepOut> Negotiator::regionsAlong(
    const std::vector<conflict::Obstruction>& obstructions, VehicleId blocker, const Vec3& start,
    const Vec3& goal) const {
  std::vector<roadmap::KeepOut> out;
  const conflict::Obstruction* path = pathOf(obstructions, blocker);
  if (!path) return out;
  const double radius = path->required_m * options_.keep_out_margin;
  for (const Vec3& p : conflict::samplePath(path->curve, radius / 2.0).points) {
    if ((p - start).norm() < 2.0 * radius || (p - goal).norm() < 2.0 * radius) continue;
    out.push_back({p, radius});
  }
  return out;
}

std::vector<roadmap::KeepOut> Negotiator::pathRegions(
    const std::vector<conflict::Obstruction>& obstructions, VehicleId blocker, const Vec3& start,
    const Vec3& goal) {
  if (paths_kept_out_of_.count(blocker)) return {};
  std::vector<roadmap::KeepOut> out = regionsAlong(obstructions, blocker, start, goal);
  if (!out.empty()) paths_kept_out_of_.insert(blocker);
  return out;
}

bool Negotiator::meetsHeadOn(const std::vector<conflict::Obstruction>& obstructions,
                             VehicleId blocker) const {
  const conflict::Obstruction* theirs = pathOf(obstructions, blocker);
  if (!theirs) return false;
  // Where the paths run within the separation, the direction each flies there, summed: the
  // sign tells whether they mostly fly against each other.
  const std::vector<Vec3>& a = base_->path.points;
  const std::vector<Vec3> b = conflict::samplePath(theirs->curve).points;
  const double r2 = theirs->required_m * theirs->required_m;
  const auto tangent = [](const std::vector<Vec3>& p, std::size_t i) -> Vec3 {
    const Vec3 d = p[std::min(i + 1, p.size() - 1)] - p[i == 0 ? 0 : i - 1];
    return d.norm() > 1e-12 ? Vec3(d.normalized()) : Vec3::Zero();
  };
  double sum = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    std::size_t best = b.size();
    double best_d2 = r2;
    for (std::size_t j = 0; j < b.size(); ++j) {
      const double d2 = (a[i] - b[j]).squaredNorm();
      if (d2 < best_d2) {
        best_d2 = d2;
        best = j;
      }
    }
    if (best < b.size()) sum += tangent(a, i).dot(tangent(b, best));
  }
  return sum < 0.0;
}

std::vector<roadmap::KeepOut> Negotiator::detourRegions(
    const std::vector<conflict::Obstruction>& obstructions, VehicleId blocker, const Vec3& start,
    const Vec3& goal) {
  if (!detoured_around_.insert(blocker).second) return {};
  return regionsAlong(obstructions, blocker, start, goal);
}

bool Negotiator::waitsLongEnoughToDetour() const {
  return options_.rescaling == config::RescalingMode::kFastest && resolved_ && timing_.blocker &&
         waitCost_s() > options_.detour_wait_fraction * base_->curve.duration();
}

double Negotiator::detourGain_s() const {
  return options_.detour_gain_fraction * base_->curve.duration();
}

double Negotiator::waitCost_s() const {
  return timing_.apply(base_->curve).tEnd() - base_->curve.tEnd();
}

namespace {

/// Adds k to `set` unless a known region lies within a tenth of its radius and is at least as
/// large; true when it was added.
bool addIfNew(std::vector<roadmap::KeepOut>& set, const roadmap::KeepOut& k) {
  const bool known = std::any_of(set.begin(), set.end(), [&](const roadmap::KeepOut& o) {
    return (o.centre_m - k.centre_m).norm() <= kSameRegionFraction * k.radius_m &&
           o.radius_m >= k.radius_m - 1e-9;
  });
  if (!known) set.push_back(k);
  return !known;
}

/// Adds each region not yet in `set` (addIfNew); true when one was added.
bool addNew(std::vector<roadmap::KeepOut>& set, const std::vector<roadmap::KeepOut>& regions) {
  bool grew = false;
  for (const roadmap::KeepOut& k : regions) grew = addIfNew(set, k) || grew;
  return grew;
}

}  // namespace

bool Negotiator::keepOutOf(const std::vector<roadmap::KeepOut>& regions) {
  return addNew(keep_out_, regions);
}

bool Negotiator::standIn(std::vector<roadmap::KeepOut> standing) {
  bool grew = false;
  for (const roadmap::KeepOut& k : standing) {
    if (addIfNew(standing_seen_, k) && !onBasePath({k}).empty()) grew = true;
  }
  standing_ = std::move(standing);
  return grew;
}

std::vector<roadmap::KeepOut> Negotiator::keepOuts() const {
  std::vector<roadmap::KeepOut> out = keep_out_;
  out.insert(out.end(), standing_.begin(), standing_.end());
  return out;
}

bool Negotiator::mayRetryReroute() const {
  const std::vector<roadmap::KeepOut> regions = keepOuts();
  if (retried_reroutes_ >= kMaxRetriedReroutes || regions.empty()) return false;
  const std::vector<Vec3>& route = base_->route;
  for (std::size_t i = 0; i + 1 < route.size(); ++i) {
    if (roadmap::entersKeepOut(route[i], route[i + 1], regions)) return true;
  }
  return false;
}

bool Negotiator::adoptIfResolves(spline::BSpline curve, std::vector<Vec3> route,
                                 std::vector<double> route_times,
                                 const std::vector<conflict::Obstruction>& obstructions,
                                 double launch_sim_s) {
  const conflict::RescaleResult r =
      conflict::rescaleToPassAfter(curve, launch_sim_s, obstructions, rescaleOptions());
  if (!r.resolved) return false;
  adopt(std::move(curve), std::move(route), std::move(route_times), r);
  return true;
}

void Negotiator::adopt(spline::BSpline curve, std::vector<Vec3> route,
                       std::vector<double> route_times, const conflict::RescaleResult& timing) {
  const std::optional<std::vector<double>> inputs = last_inputs_;
  setBase(std::move(curve), std::move(route), std::move(route_times));
  timing_ = timing;
  resolved_ = true;
  last_inputs_ = inputs;
}

bool Negotiator::adoptIfEarlier(spline::BSpline curve, std::vector<Vec3> route,
                                std::vector<double> route_times,
                                const std::vector<conflict::Obstruction>& obstructions,
                                double launch_sim_s, const std::vector<roadmap::KeepOut>& regions,
                                double min_gain_s) {
  const conflict::RescaleResult r =
      conflict::rescaleToPassAfter(curve, launch_sim_s, obstructions, rescaleOptions());
  if (!r.resolved || r.apply(curve).tEnd() > rescaled().tEnd() - min_gain_s) return false;
  adopt(std::move(curve), std::move(route), std::move(route_times), r);
  keepOutOf(regions);
  return true;
}

void Negotiator::checkFrozen(const std::vector<conflict::Obstruction>& obstructions,
                             double launch_sim_s) {
  const spline::BSpline mine = rescaled();
  frozen_conflict_ =
      conflict::firstConflict(conflict::makeTimedCurve(mine, launch_sim_s), obstructions);
  resolved_ = !frozen_conflict_;
}

std::vector<double> Negotiator::rescaledWaypointTimes() const {
  std::vector<double> times = base_->route_times;
  const double t0 = base_->curve.tBegin();
  for (double& t : times) t = timing_.timeOf(t, t0);
  return times;
}

}  // namespace swarm::agent
