#pragma once
/// Decentralized priority-ID conflict resolution by knot rescaling: the thesis's ranking (closer
/// to where the paths meet passes first) and its knot shift (Ch. 4), or faster retimings.
///
/// Why the negotiation terminates. Every vehicle ranks the swarm with the same deterministic
/// function of shared data only: vehicles that can no longer yield first (lost or failed, then
/// those flying a committed trajectory), then among the negotiating ones
/// the thesis' rule for each pair whose *paths* come within the required separation — the
/// vehicle with the shorter arc length to that meeting region passes first, ties by lower id —
/// and a fixed tie-break that turns the pairwise rule into one total order. The rank uses path
/// geometry only: stretching or shifting all knots keeps it, and the thesis's knot shift, which
/// moves the first p + 1 spans by millimetres (BSpline::withKnotsShiftedAfterStart), is undone
/// before ranking (spline::withoutKnotShift), so ranks never change while vehicles rescale. A
/// vehicle's trajectory is a pure function of its own path and the trajectories of the vehicles
/// ranked above it (it retimes its knots just enough to pass after all of them).
/// By induction on the rank, the first vehicle never changes, and once the first k are fixed the
/// (k+1)-th is fixed after one computation: with n vehicles the swarm settles after at most n
/// rounds of message propagation, and nobody republishes an unchanged trajectory.
///
/// Re-routing (issue 12). Where no rescaling within max_delay_s (and, stretching, within
/// max_stretch: a crawl would hold everyone behind it in turn) passes everyone above, the
/// vehicle plans a new path around the regions where vehicles stand still now (the end of
/// every trajectory, where its vehicle parks; holding, failed, lost and unheard vehicles) and,
/// once per blocker, around the path of the vehicle it could not pass (two vehicles swapping
/// along one line), as a query-time keep-out on the shared roadmap. It re-routes only when a
/// region on its path was never seen before or a blocker's path is new, and adopts the new path
/// only when its rescaling resolves. Regions where someone stood and stands no longer (a peer
/// lost for a moment and heard again) are no longer kept out of, but stay seen. The regions come
/// from the finitely many trajectories of a finite swarm (a blocker's path is added at most once
/// per blocker id), and the set of regions ever seen only grows; besides, while its path still
/// enters a region it keeps out of (the route around them was tried while vehicles still moved
/// through its way, and left), it tries again, adopting such a retry at most
/// agent::Negotiator::kMaxRetriedReroutes times. So every vehicle re-routes finitely often; a
/// new path changes the geometry, so ranks may change once per re-route, and after the last
/// re-route of the swarm the argument above applies unchanged: negotiation still terminates.
///
/// Detours. Where the rescaling resolves but waits for a vehicle above longer than a fraction of
/// the vehicle's own flight (agent::NegotiatorOptions::detour_wait_fraction), it plans once per
/// such blocker a path around the blocker's path and adopts it only when its rescaling resolves
/// and arrives earlier by a set gain. Each blocker is tried at most once, so a vehicle detours at
/// most n − 1 times; like a re-route, a detour changes the geometry and the ranks once, and the
/// argument above applies after the last one. The thesis's rescaling mode never detours.

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <tuple>
#include <vector>

#include "swarm/config/kinds.h"
#include "swarm/conflict/conflict.h"
#include "swarm/core/types.h"

namespace swarm::conflict {

/// A path sampled by arc length, with its bounding box, for geometric priority checks.
struct PathSamples {
  std::vector<Vec3> points;
  std::vector<double> arc_length_m;
  Vec3 box_min = Vec3::Zero();
  Vec3 box_max = Vec3::Zero();
  std::uint64_t digest = 0;  ///< FNV-1a of the points: equal digests, equal paths
};

/// Samples the curve's geometry every spacing_m or finer (chord length approximates arc length),
/// uniformly in its parameter: sample i of n is at the fraction i/n of the domain, which stays
/// true of any curve retimed from it by a stretch or shift of all its knots (not of the thesis's
/// shift of the knots after the leading p + 1, which lengthens the first span only).
PathSamples samplePath(const spline::BSpline& curve, double spacing_m = 0.2);

/// Which of two vehicles passes first where their paths meet.
struct PairPriority {
  bool meets = false;    ///< the paths come within the required separation somewhere
  bool a_first = true;   ///< valid when meets
  double a_arc_m = 0.0;  ///< arc length of a to its first sample near b's path
  double b_arc_m = 0.0;
  double a_fraction = 0.0;  ///< fraction of a's parameter domain at that sample
  double b_fraction = 0.0;
};

/// The thesis rule on geometry: the vehicle closer (by arc length along its own path) to the
/// region where the paths meet passes first; equal lengths (within 1 mm) fall back to the
/// lower id. Two cases timing alone could never resolve come first (the project's additions to
/// the thesis's rule): a vehicle whose start lies on the other's path goes first (waiting there
/// would block it), and one whose goal lies on the other's path goes last (it parks there).
/// Symmetric: pairPriority(b, a) is the mirror of pairPriority(a, b).
PairPriority pairPriority(VehicleId a, const PathSamples& pa, VehicleId b, const PathSamples& pb,
                          double required_m);

/// In flight, whether committed vehicle a passes before b where their paths meet: the one that
/// reaches the meeting region earlier on its timed trajectory goes first (the order their
/// negotiation gave them, so a vehicle ahead never waits for one behind it), and when both
/// reach it within tie_s of each other, pairPriority's geometric rule decides. pa and pb sample
/// the curves of ta and tb (or curves they were retimed from by stretching or shifting all
/// knots); a time is read as begin + fraction·duration, so samples taken before a thesis knot
/// shift δ give a time early by δ·(1 − fraction). nullopt when the paths never meet.
/// Symmetric: swapping a and b negates the answer.
std::optional<bool> passesFirstInFlight(VehicleId a, const PathSamples& pa, const TimedCurve& ta,
                                        VehicleId b, const PathSamples& pb, const TimedCurve& tb,
                                        double required_m, double tie_s);

/// How far a vehicle can still change its trajectory; lower tiers rank first.
enum class RankTier : int {
  kCannotYield = 0,  ///< lost or failed: stays where it is
  kCommitted = 1,    ///< flying its committed trajectory
  kNegotiating = 2,  ///< may still rescale
};

/// What ranking needs to know of one vehicle.
struct RankEntry {
  VehicleId id;
  RankTier tier = RankTier::kNegotiating;
  const PathSamples* path = nullptr;
};

/// pairPriority by the ids and path digests of both vehicles: a negotiation round ranks every
/// pair of the swarm, and recomputes only the pairs whose paths changed since (a path changes
/// with a re-route, not with a retiming). Bounded: it empties itself past kMaxEntries. Not
/// thread-safe.
class PairPriorityCache {
 public:
  static constexpr std::size_t kMaxEntries = 1 << 16;
  PairPriority get(VehicleId a, const PathSamples& pa, VehicleId b, const PathSamples& pb,
                   double required_m);
  std::size_t size() const { return entries_.size(); }

 private:
  using Key = std::tuple<std::uint32_t, std::uint64_t, std::uint32_t, std::uint64_t, double>;
  std::map<Key, PairPriority> entries_;
};

/// Total order, highest priority first: by tier, then inside each tier
/// repeatedly the vehicle that no remaining vehicle must pass before
/// (ties by id); a cycle of pairwise rules is broken by taking the remaining vehicle that must
/// yield to the fewest others, then the lower id. Deterministic for equal input in any order.
/// `cache`, when given, serves the pairwise rule.
std::vector<VehicleId> rankVehicles(std::vector<RankEntry> entries, double required_m,
                                    PairPriorityCache* cache = nullptr);

/// Options of the rescaling search.
struct RescaleOptions {
  config::RescalingMode mode = config::RescalingMode::kFastest;
  double max_delay_s = 120.0;  ///< largest extra duration accepted, simulated seconds
  /// Largest knot stretch (fastest mode). A vehicle slowed further would crawl through the space
  /// it shares with the others for that much longer, where each of them must wait for it in
  /// turn; past this it hovers at its start instead (the knot shift) and flies at its speed.
  double max_stretch = 2.0;
  double min_step_s = 0.25;    ///< smallest increment of the delay per iteration (fastest)
  double thesis_step_s = 0.5;  ///< the thesis rescaling's step δ (Ch. 4: 0.5)
  int max_iterations = 400;
  /// Whether a candidate curve may be flown (limits, static clearance); the thesis rescaling
  /// changes the geometry of the first spans, so its candidates are checked. Empty: all may.
  std::function<bool(const spline::BSpline&)> admissible;
};

/// Outcome of rescaling one vehicle against the vehicles ranked above it.
struct RescaleResult {
  bool resolved = false;
  double factor = 1.0;               ///< knot stretch about the start (1 = unchanged)
  double delay_s = 0.0;              ///< shift of every knot: hover at the start this long
  double knot_shift_s = 0.0;         ///< the thesis's δ on every knot after the leading p + 1
  std::optional<VehicleId> blocker;  ///< who could not be passed, when unresolved
  int iterations = 0;
  /// The rescaled curve: same geometry (the thesis shift: nearly, see
  /// BSpline::withKnotsShiftedAfterStart), new knots.
  spline::BSpline apply(const spline::BSpline& base) const {
    const spline::BSpline shifted =
        knot_shift_s > 0.0 ? base.withKnotsShiftedAfterStart(knot_shift_s) : base;
    return shifted.scaledInTime(base.tBegin(), factor).shiftedInTime(delay_s);
  }
  /// When the rescaled curve passes the point the base curve passes at t_s (starting at
  /// t_begin_s).
  double timeOf(double t_s, double t_begin_s) const {
    const double shifted = t_s > t_begin_s ? t_s + knot_shift_s : t_s;
    return t_begin_s + factor * (shifted - t_begin_s) + delay_s;
  }
  bool sameTimingAs(const RescaleResult& o) const {
    return factor == o.factor && delay_s == o.delay_s && knot_shift_s == o.knot_shift_s;
  }
};

/// A higher-ranked vehicle's trajectory (owned) with the separation it requires.
struct Obstruction {
  VehicleId id;
  spline::BSpline curve;     ///< knots in simulated seconds
  double start_sim_s = 0.0;  ///< absolute simulated time of curve.tBegin()
  double required_m = 0.0;
  double speed_bound_mps = 0.0;  ///< hull bound of the curve's speed
  /// Absolute simulated times between which the obstruction binds (default: always). A
  /// lower-priority vehicle in flight binds only until it can have heard a new plan and given
  /// way to it, and again once it has parked at its end.
  double binds_from_sim_s = -std::numeric_limits<double>::infinity();
  double binds_until_sim_s = std::numeric_limits<double>::infinity();
  /// The curve as a TimedCurve (points into this object).
  TimedCurve timed() const { return TimedCurve{&curve, start_sim_s}; }
};

/// The obstruction seen only from absolute time t0 on: its curve's part after t0 (or a hover at
/// its end point once it has ended). Before its own start an obstruction holds at its first
/// point, so without this a vehicle checked from now would meet where the other was in the past.
/// It binds from t0 at the earliest: an obstruction whose binding window closed before t0 no
/// longer binds.
Obstruction clippedFrom(const Obstruction& o, double t0);

/// The separation check of `mine` against an obstruction, over the time it binds.
SeparationReport checkAgainst(const TimedCurve& mine, const Obstruction& o);

/// Builds an obstruction and its speed bound.
Obstruction makeObstruction(VehicleId id, spline::BSpline curve, double start_sim_s,
                            double required_m);

/// The earliest conflict of `mine` with any obstruction.
struct FirstConflict {
  VehicleId with;
  double t_sim_s = 0.0;  ///< absolute simulated time
};

/// Earliest time `mine` comes closer to an obstruction than it requires, if ever.
std::optional<FirstConflict> firstConflict(const TimedCurve& mine,
                                           const std::vector<Obstruction>& higher);

/// New knots for `base` (launched at start_time, simulated clock) that keep the required
/// separation from every obstruction over all time, on the same path. Mode
/// fastest: two searches, each delaying the passage of the first remaining conflict point by
/// max(min_step, required/v̄) per step — stretching the knots about the start (slower
/// everywhere, up to max_stretch) and shifting them all (hovering at the start, then flying at
/// the planned speed); the one that arrives earlier wins. Mode thesis: δ = 0, step, 2·step, … added
/// to every knot after the leading p + 1 (Ch. 4: Table 4-1's +0.5, +1.0, +1.5) until the check
/// passes, skipping candidates `admissible` refuses. Conflicts while holding at the start, or
/// parked at the goal with a blocker that stands still then, cannot be fixed by timing and leave
/// the result unresolved; one that passes by the goal after the arrival is passed by arriving
/// later (swarm64: a path that passed between two neighbours' goals left one of them relaunching
/// for ever). Obstructions that neverMeet the base are left out first.
RescaleResult rescaleToPassAfter(const spline::BSpline& base, double start_sim_s,
                                 const std::vector<Obstruction>& higher,
                                 const RescaleOptions& options = {});

/// True when the control-point hulls of a and b (growing as the curves hold still before and
/// after) are farther apart than required_m, so no conflict is possible at any time.
bool hullsApart(const spline::BSpline& a, const spline::BSpline& b, double required_m);

/// True when every window of p + 1 consecutive control points of a (the hull that holds a span,
/// whatever the knots) lies farther than required_m from every such window of b: no timing of
/// either curve brings them into conflict. Knot rescaling moves only knots, so an obstruction
/// that never meets the base plan is left out of its whole search.
bool neverMeet(const spline::BSpline& a, const spline::BSpline& b, double required_m);

}  // namespace swarm::conflict
