#pragma once
/// The launch negotiation's arithmetic: owns the vehicle's base plan and its knot rescaling
/// against the vehicles ranked above it (ranked by the thesis's geometric priority rule; knots
/// shifted or stretched as conflict/negotiation.h does). Decides nothing about when to launch
/// (launch_agreement.h) and publishes nothing.

#include <functional>
#include <map>
#include <optional>
#include <set>
#include <utility>
#include <vector>

#include "swarm/agent/peer_health.h"
#include "swarm/agent/peer_obstructions.h"
#include "swarm/agent/peer_table.h"
#include "swarm/conflict/negotiation.h"
#include "swarm/plan/pipeline.h"
#include "swarm/roadmap/query.h"

namespace swarm::agent {

/// Options of the negotiation.
struct NegotiatorOptions {
  double separation_m = 1.0;       ///< required distance between vehicle centres
  double max_delay_sim_s = 120.0;  ///< largest delay accepted, simulated seconds
  /// A re-route keeps this multiple of an obstruction's required distance from what stands
  /// still (room for the spline's deviation from its waypoints).
  double keep_out_margin = 1.25;
  /// Waiting longer than this fraction of the base plan's duration for a vehicle above is worth
  /// a detour around its path (fastest rescaling only: the thesis's mode only rescales)...
  double detour_wait_fraction = 0.2;
  /// ...adopted when it arrives at least this fraction of that duration earlier.
  double detour_gain_fraction = 0.1;
  config::RescalingMode rescaling = config::RescalingMode::kFastest;
  double rescale_step_s = 0.5;  ///< the thesis rescaling's δ step, simulated seconds
  /// Throws std::invalid_argument naming the bad field and value.
  void validate() const;
};

/// The base plan: unscaled trajectory (knots from 0), its route, when the curve passes each
/// route waypoint, and sampled geometry.
struct BasePlan {
  spline::BSpline curve;
  std::vector<Vec3> route;
  std::vector<double> route_times;
  conflict::PathSamples path;
  double length_m() const { return path.arc_length_m.back(); }
};

/// Outcome of one negotiation round.
struct NegotiationRound {
  bool changed = false;  ///< the rescaled trajectory differs from the previous round's
  bool skipped = false;  ///< the inputs equal the previous round's: nothing was recomputed
  std::size_t rank = 0;  ///< 1-based rank of this vehicle
  std::size_t ranked = 0;
  /// What the rescale depends on: the vehicles above (id, revision, health) and whatever the
  /// caller adds (obstacles, unheard starts, the launch). Equal inputs give the equal result.
  std::vector<double> inputs;
};

/// Rescales the base plan to pass after everyone ranked above. Every vehicle ranks the swarm
/// with the same deterministic function of shared data (conflict::rankVehicles; tiers: cannot
/// yield, committed, negotiating): see conflict/negotiation.h for why this terminates. Not
/// thread-safe.
class Negotiator {
 public:
  /// `admissible` tells whether a rescaled curve may be flown (the thesis rescaling changes the
  /// first spans' geometry: limits and static clearance are checked again); empty: always.
  Negotiator(NegotiatorOptions options, VehicleId self,
             std::function<bool(const spline::BSpline&)> admissible = {});

  /// A new base plan (first plan, or a replan before launch): the timing starts afresh.
  void setBase(spline::BSpline curve, std::vector<Vec3> route, std::vector<double> route_times);
  bool hasBase() const { return base_.has_value(); }
  const BasePlan& base() const { return *base_; }

  /// The obstructions of the vehicles ranked above this one, seen from now on, and of those
  /// below waiting at their starts as `viewer` sees them (PeerObstructions::waiting).
  std::vector<conflict::Obstruction> obstructionsAbove(
      const PeerTable& peers, const PeerHealth& health, const PeerObstructions& view,
      double now_wall_s, PeerObstructions::Viewer viewer, NegotiationRound* round);
  /// Whether the peer's path meets the base path (conflict::pairPriority), cached per peer
  /// revision.
  bool meets(VehicleId id, const Peer& peer);
  /// Finds the knot rescaling that passes every obstruction, launching at launch_sim_s; skipped
  /// when round.inputs equal the last rescale's (a peer ranked below changed, or nothing did).
  NegotiationRound rescale(const std::vector<conflict::Obstruction>& obstructions,
                           double launch_sim_s, NegotiationRound round);
  /// Where the obstructions stand still for ever: holding, failed or unheard vehicles, a lost
  /// vehicle's region, the end of every vehicle's trajectory (it parks at its goal), and
  /// obstacles seen standing still (a stranger parked on the path, issue 15; moving obstacles
  /// are left to timing). Regions around `goal` are left out (no path can avoid them); one around
  /// the start stays (a route leaves it without going deeper, see roadmap::entersKeepOut). These
  /// are what timing cannot pass and a re-route can. All of them, near the base path or not: a
  /// route around the ones on it must not run into the others (swarm64 at 10x: a vehicle parked
  /// short of its goal routed around one vehicle parked on its way, into another beside it, and
  /// never resumed).
  std::vector<roadmap::KeepOut> standingRegions(
      const std::vector<conflict::Obstruction>& obstructions, const Vec3& goal) const;
  /// The regions the base path passes through: only a new one of these makes a re-route worth
  /// trying.
  std::vector<roadmap::KeepOut> onBasePath(const std::vector<roadmap::KeepOut>& regions) const;
  /// The path of the blocker that timing could not pass, as a chain of regions along it, once
  /// per blocker (empty afterwards, for a vehicle that stands still: standingRegions covers it,
  /// and for an obstacle, whose predicted line is no path it will fly). For a pair that swaps along
  /// one line (each goal the other's start) no timing and no region where someone stands still
  /// separates them; beside the other's path, they pass. Regions within two region radii of `start`
  /// or `goal` are left out: the vehicle leaves its start and reaches its goal there, where the
  /// other is not yet or no longer.
  std::vector<roadmap::KeepOut> pathRegions(const std::vector<conflict::Obstruction>& obstructions,
                                            VehicleId blocker, const Vec3& start, const Vec3& goal);
  /// Whether the base path and the blocker's path mostly run against each other where they come
  /// within the separation (the sum of the dot products of their directions there is negative).
  /// Only then is the blocker's path worth keeping out of; one flying the same way is passed by
  /// waiting behind it.
  bool meetsHeadOn(const std::vector<conflict::Obstruction>& obstructions, VehicleId blocker) const;
  /// The blocker's path as pathRegions makes it, for a detour tried because waiting for the
  /// blocker costs more than a detour might (see adoptIfEarlier): once per blocker, apart from
  /// pathRegions' own once (an unresolvable conflict may still need the regions later). Empty
  /// when tried before or when the blocker has no path.
  std::vector<roadmap::KeepOut> detourRegions(
      const std::vector<conflict::Obstruction>& obstructions, VehicleId blocker, const Vec3& start,
      const Vec3& goal);
  /// How long after its base plan the current timing arrives (delay and stretch), seconds.
  double waitCost_s() const;
  /// The current timing resolves but waits for timing().blocker longer than
  /// detour_wait_fraction of the base duration (fastest rescaling only).
  bool waitsLongEnoughToDetour() const;
  /// The least gain, seconds, a detour must bring (detour_gain_fraction of the base duration).
  double detourGain_s() const;
  /// Tries `curve`, planned around the current keep-outs and `regions`, as the new base plan:
  /// adopted, with its rescaling and with `regions` kept out of from now on, only when that
  /// rescaling resolves every obstruction and arrives at least min_gain_s earlier than the
  /// current timing. Each adoption strictly advances the arrival and each blocker is tried once
  /// (detourRegions), so a vehicle detours finitely often (the termination argument of
  /// conflict/negotiation.h holds as for re-routes).
  bool adoptIfEarlier(spline::BSpline curve, std::vector<Vec3> route,
                      std::vector<double> route_times,
                      const std::vector<conflict::Obstruction>& obstructions, double launch_sim_s,
                      const std::vector<roadmap::KeepOut>& regions, double min_gain_s);
  /// Adds regions to keep out of on every later plan (a blocker's path); true when one of them is
  /// new (a re-route is worth trying only then, which bounds the re-routes: the regions come from
  /// a finite swarm). A region within a tenth of its radius of a known one at least as large is
  /// not new.
  bool keepOutOf(const std::vector<roadmap::KeepOut>& regions);
  /// Where others stand still now (standingRegions), kept out of on later plans until the next
  /// call replaces them: a peer marked lost for a moment under load and heard again, or a
  /// stranger that moved on, stands there no more (swarm64: hundreds of such regions, kept for
  /// good, left a vehicle a route that timing could not pass). True when one of them on the base
  /// path was never seen before: every region ever seen is remembered, and only that set's
  /// growth makes a re-route worth trying, so a peer lost and heard again at the same place
  /// re-routes nobody twice.
  bool standIn(std::vector<roadmap::KeepOut> standing);
  /// Every region kept out of now: the blockers' paths and where others stand.
  std::vector<roadmap::KeepOut> keepOuts() const;
  /// The blockers' paths alone (keepOutOf, adoptIfEarlier): where others stood at the last
  /// negotiation is no guide in flight, which sees where they stand now.
  const std::vector<roadmap::KeepOut>& pathKeepOuts() const { return keep_out_; }
  /// Whether a re-route around the regions already kept out of is worth trying although none is
  /// new: the base route still enters one (a route around them was found while timing could
  /// not yet pass vehicles that still moved through it, and was left; swarm64's last vehicle
  /// relaunched for 400 s beside two parked ones), and fewer than kMaxRetriedReroutes such
  /// retries were adopted (a bound, so re-routes stay finite: conflict/negotiation.h).
  bool mayRetryReroute() const;
  /// A retried re-route was adopted.
  void retriedRerouteAdopted() { ++retried_reroutes_; }
  static constexpr int kMaxRetriedReroutes = 4;
  /// Tries `curve` as the new base plan: adopted, with its rescaling, only when that resolves
  /// every obstruction (the project's rule, not the thesis's, which only rescales: where no timing
  /// separates two vehicles, the lower one re-routes).
  bool adoptIfResolves(spline::BSpline curve, std::vector<Vec3> route,
                       std::vector<double> route_times,
                       const std::vector<conflict::Obstruction>& obstructions, double launch_sim_s);
  /// Checks the current timing (frozen inside the launch guard) against the obstructions.
  void checkFrozen(const std::vector<conflict::Obstruction>& obstructions, double launch_sim_s);
  /// What the last frozen check found in the way (empty when it was clear or none ran since the
  /// last rescale).
  const std::optional<conflict::FirstConflict>& frozenConflict() const { return frozen_conflict_; }

  /// The current timing against the unscaled plan.
  const conflict::RescaleResult& timing() const { return timing_; }
  /// The base plan rescaled by the current timing.
  spline::BSpline rescaled() const { return timing_.apply(base_->curve); }
  /// Waypoint times of the rescaled plan.
  std::vector<double> rescaledWaypointTimes() const;
  /// The current timing passes everyone ranked above.
  bool resolved() const { return resolved_; }
  /// Everyone ranked above whose path meets this one has committed or cannot yield: a vehicle
  /// waits only for those its trajectory can meet (paths apart never conflict, whatever the
  /// timing), so independent groups launch in parallel.
  bool aboveSettled() const { return above_settled_; }
  /// The highest-ranked vehicle above whose path meets this one's and which still negotiates.
  std::optional<VehicleId> unsettledAbove() const { return unsettled_above_; }
  /// A vehicle ranked above that still negotiates and whose path meets this one's passes
  /// within keep_out_margin separations of this one's start, where it waits: that vehicle may
  /// be unable to settle until this one leaves (LaunchSituation::blocks_above).
  bool blocksAbove() const { return blocks_above_; }

 private:
  /// Makes `curve` (on `route`) the base path with `timing`, keeping the last rescale's inputs:
  /// what adoptIfResolves and adoptIfEarlier do once their rescaling qualifies.
  void adopt(spline::BSpline curve, std::vector<Vec3> route, std::vector<double> route_times,
             const conflict::RescaleResult& timing);
  /// The rescaling search's options for this vehicle.
  conflict::RescaleOptions rescaleOptions() const;
  /// The blocker's longest moving trajectory among the obstructions (an obstacle's predicted
  /// line is none), or null.
  static const conflict::Obstruction* pathOf(const std::vector<conflict::Obstruction>& obstructions,
                                             VehicleId blocker);
  /// The blocker's longest moving trajectory as a chain of keep-out regions (pathRegions).
  std::vector<roadmap::KeepOut> regionsAlong(const std::vector<conflict::Obstruction>& obstructions,
                                             VehicleId blocker, const Vec3& start,
                                             const Vec3& goal) const;

  NegotiatorOptions options_;
  VehicleId self_;
  std::function<bool(const spline::BSpline&)> admissible_;
  std::optional<BasePlan> base_;
  conflict::RescaleResult timing_;
  bool resolved_ = false;
  std::optional<conflict::FirstConflict> frozen_conflict_;
  bool above_settled_ = false;
  std::optional<VehicleId> unsettled_above_;
  bool blocks_above_ = false;
  std::optional<std::vector<double>> last_inputs_;
  std::vector<roadmap::KeepOut> keep_out_;
  std::vector<roadmap::KeepOut> standing_;       ///< standIn's latest regions
  std::vector<roadmap::KeepOut> standing_seen_;  ///< every region standIn was ever given
  std::set<VehicleId> paths_kept_out_of_;
  std::set<VehicleId> detoured_around_;
  int retried_reroutes_ = 0;
  /// Whether each peer's path meets the base path, by peer revision (paths change only with a
  /// new revision; the cache empties with a new base).
  std::map<VehicleId, std::pair<std::uint32_t, bool>> meets_;
  /// The ranking's pairwise rule over the whole swarm, by path digests.
  conflict::PairPriorityCache pair_cache_;
};

}  // namespace swarm::agent
