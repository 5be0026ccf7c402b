#pragma once
/// In-flight changes of a trajectory (the thesis's responses, §1.1, §3.3–3.4: time scaling for a
/// moving obstruction, a roadmap detour for a new static obstacle; here by re-fitting, not by
/// knot edits, see docs/architecture.md): the part already flown is kept,
/// and from a splice time onwards a new tail is fitted from the flown position, velocity and
/// acceleration, so the published curve stays C² through the splice.
///
/// Time frame: every curve here has knots in simulated seconds from its start (as published),
/// and `start_sim_s` places knot 0 on the vehicle's absolute simulated clock (the frame of the
/// obstructions, see conflict::Obstruction).

#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "swarm/conflict/negotiation.h"
#include "swarm/plan/pipeline.h"
#include "swarm/plan/validity.h"

namespace swarm::plan {

/// Position, velocity and acceleration of a curve at time t_s (its own knot frame).
struct CurveState {
  double t_s = 0.0;
  Vec3 p_m = Vec3::Zero();
  Vec3 v_mps = Vec3::Zero();
  Vec3 a_mps2 = Vec3::Zero();
};

/// The state of `curve` at t_s (clamped into its domain; zero derivatives outside it).
CurveState stateAt(const spline::BSpline& curve, double t_s);

/// Tunables of the in-flight replanner.
struct ReplanOptions {
  /// Time scaling first (the thesis's response, done by retimed): slow-down factors on the
  /// remaining path, each until past the conflict and to the end, tried earliest arrival first.
  std::vector<double> slow_factors = {1.25, 1.5, 2.0, 3.0, 4.0, 6.0};
  /// A slow-down that delays the arrival by more than this fraction of the flight left is a
  /// crawl: avoidMoving tries it only after a stop on the path, and a resume (clearedByTiming)
  /// not at all, as waiting at a hover and resuming later costs less (antipodal24: slowed by 6
  /// to the end, a vehicle arrived 250 s late and set the makespan at 10.8 x T*).
  double max_slow_down_delay_fraction = 1.0;
  /// Lateral offsets of the kinodynamic detour, as multiples of the obstruction's required
  /// distance.
  std::vector<double> detour_offsets = {1.2, 1.6, 2.2, 3.0};
  /// Spacing of the samples of the remaining curve a same-path retiming interpolates (the
  /// geometry then differs from the old curve by less than 1 cm: 7.05 mm measured on a bending
  /// path, tests/test_replan.cpp).
  double resample_spacing_m = 0.5;
  /// Weights of the detour cost w_length·L + w_clearance·C + w_delay·D (lowest wins): L the tail's
  /// length over the old remaining length, C = 1 / (smallest margin over the required distance
  /// + 0.1 m) in 1/m, D the arrival delay over the old remaining duration. The project's own
  /// cost: only its weighted-sum form is the dynamic-JPS paper's Φ = αP + βQ + γV (whose P is a
  /// heading change, Q a distance from the old path, V a limit violation).
  double w_length = 1.0;
  double w_clearance = 0.5;
  double w_delay = 1.0;
};

/// What the new trajectory must keep clear of.
struct Threats {
  /// Vehicles and predicted dynamic obstacles, absolute simulated time, each with its distance.
  std::vector<conflict::Obstruction> moving;
};

/// How a replan changed the trajectory.
enum class ReplanKind {
  kTimeScaled,     ///< same path, slower from the splice on
  kDetour,         ///< kinodynamic detour around a moving obstruction
  kRoadmapDetour,  ///< new static obstacle: detour on the updated roadmap (thesis §3.4)
  kStop,           ///< braking to a hover on the path (nothing else was clear)
  kMakeWay,        ///< off the path to a hover where no other vehicle still has to pass
};
const char* toString(ReplanKind k);

/// A new trajectory for the vehicle.
struct Replan {
  ReplanKind kind = ReplanKind::kTimeScaled;
  spline::BSpline curve;            ///< whole trajectory: unchanged head + fitted tail
  std::vector<Vec3> route;          ///< waypoints of the tail (first: the splice point)
  std::vector<double> route_times;  ///< their times on `curve`
  double splice_time_s = 0.0;       ///< knot time of the splice on `curve`
  double factor = 1.0;              ///< slow-down factor of the tail (1: none)
  std::string note;                 ///< what was tried, for the log
};

/// Why a replan produced no trajectory (kOk: it did). Expected outcomes, not errors.
enum class ReplanStatus {
  kOk,
  kNothingAhead,       ///< the splice lies at or past the end of the curve: nothing to retime
  kLimitsUnreachable,  ///< no tail fits v_max and a_max from the splice state through the route
  kSpliceNotFree,      ///< the fitted tail still cut the static map after every densification
  kNoClearDetour,      ///< no slow-down, kinodynamic detour or stop is clear of the obstructions
  kRouteUnrepairable,  ///< the global planner finds no free route around the block or to the goal
  kStillObstructed,    ///< a repaired route stays obstructed at every slow-down factor
  kAtGoal,             ///< resuming from a rest that already is the goal
};
/// Stable snake_case name for logs.
const char* toString(ReplanStatus s);

/// Outcome of a replan: the status and, when it is kOk, the new trajectory.
struct ReplanResult {
  ReplanStatus status = ReplanStatus::kNoClearDetour;
  Replan replan;  ///< meaningful only when ok()
  /// When still obstructed: what the unslowed new route met first ("obstruction 6 at t 37.2").
  std::string blocker;
  /// True when `replan` holds a new trajectory.
  bool ok() const { return status == ReplanStatus::kOk; }
};

/// Everything a replan starts from.
struct ReplanInput {
  const spline::BSpline* current = nullptr;  ///< the trajectory being flown
  double start_sim_s = 0.0;                  ///< absolute simulated time of its knot 0
  double splice_time_s = 0.0;                ///< knot time from which it may change
  std::vector<Vec3> route;                   ///< current waypoints (interpolated by `current`)
  std::vector<double> route_times;           ///< their times on `current`
  Vec3 goal_m = Vec3::Zero();
  /// True once the search must end: a replan finished after the body passed its splice cannot
  /// be flown. Slow-downs and detours are tried only while it is false; a stop on the path, the
  /// cheap answer that is left, is still tried. Empty: no limit.
  std::function<bool()> out_of_time;
  bool outOfTime() const { return out_of_time && out_of_time(); }
  /// Latest knot time at which a slow-down or a detour may arrive (avoidMoving); past it only a
  /// stop on the path answers. Giving way in flight is pairwise: vehicles that each give way to
  /// the next in a ring all slow again at every check, without this bound for ever.
  double latest_end_s = std::numeric_limits<double>::infinity();
};

/// A splice time on `current`: t_s, or the knot of `current` within kSpliceSnap_s of it. A splice
/// a hair after a knot left a knot span of 2e-13 s that every peer drops as malformed
/// (msg::validateTrajectory), so they went on seeing the trajectory it replaced (antipodal24 in
/// process: a vehicle that made way stayed parked, to its peers, on another's start for ever).
double spliceTimeOn(const spline::BSpline& current, double t_s);
constexpr double kSpliceSnap_s = 1e-3;

/// True when `curve` (from knot time from_s on) keeps every moving obstruction's distance and
/// the static clearance; the first conflicting obstruction and time go to `why`.
bool trajectoryClear(const spline::BSpline& curve, double start_sim_s, double from_s,
                     const Threats& threats, const ValidityChecker& validity,
                     std::string* why = nullptr);

/// Knot time of the first conflict of `curve` (from from_s on) with the moving obstructions or
/// the static map; +infinity when clear.
double firstConflictTime(const spline::BSpline& curve, double start_sim_s, double from_s,
                         const Threats& threats, const ValidityChecker& validity);

/// Keeps `current` up to the splice and continues it through `route` (first point = the
/// splice point) from the splice state, with interval durations at least `min_durations_s`;
/// densifies where the tail cuts too close to a static obstacle (as fitSafeSpline does).
ReplanResult spliceThrough(const ReplanInput& in, std::vector<Vec3> route,
                           std::vector<double> min_durations_s, const ValidityChecker& validity,
                           const PlanOptions& plan);

/// Same path, slower: the remaining curve sampled every resample_spacing_m and re-fitted with
/// its old interval durations times a factor that ramps from 1 at the splice to `factor` over
/// the braking distance, so the change of speed stays within a_max; from where the old curve is
/// at resume_at_s on it ramps back to 1 over the same distance (infinity: slower to the end).
ReplanResult retimed(const ReplanInput& in, double factor, const ValidityChecker& validity,
                     const PlanOptions& plan, const ReplanOptions& options,
                     double resume_at_s = std::numeric_limits<double>::infinity());

/// Brakes along the path to a hover as early as the limits allow and stays there.
ReplanResult stopOnPath(const ReplanInput& in, const ValidityChecker& validity,
                        const PlanOptions& plan, const ReplanOptions& options);

/// Replans around moving obstructions: time scaling first (every factor slowed only until past
/// the first conflict and slowed to the end, the earliest arrival that clears), then the
/// best-scored kinodynamic detour (lateral offsets about the first conflict, each fitted within
/// v_max and a_max from the splice state and checked against the predicted obstructions and the
/// static map, then retimed if needed), each arriving by in.latest_end_s, then a stop on the
/// path. kNoClearDetour when nothing is clear.
ReplanResult avoidMoving(const ReplanInput& in, const Threats& threats,
                         const ValidityChecker& validity, const PlanOptions& plan,
                         const ReplanOptions& options);

/// Thesis §3.4 for a new static obstacle: finds the last route waypoint before the blocked
/// part and the first after it, queries a detour between them on the (already updated)
/// roadmap, splices it into the route and regenerates the whole tail from the splice state (the
/// thesis, §3.5.1, regenerates the whole spline, flown part included);
/// falls back to a query from the splice point to the goal. The result is then kept clear of
/// the moving obstructions by the same time scaling as avoidMoving. kRouteUnrepairable when the
/// planner finds no route, kStillObstructed when timing cannot clear it, or the splice's status.
ReplanResult avoidStatic(const ReplanInput& in, const Threats& threats,
                         const ValidityChecker& validity, const PlanOptions& plan,
                         const ReplanOptions& options);

/// From a rest short of the goal (after a stop on the path): a new route from there to the goal
/// with the global planner, fitted from the splice and made clear of the moving obstructions by
/// time scaling. kAtGoal when the rest is the goal, kRouteUnrepairable when there is no route
/// (yet), kStillObstructed when timing cannot clear it, or the splice's status.
ReplanResult resumeToGoal(const ReplanInput& in, const Threats& threats,
                          const ValidityChecker& validity, const PlanOptions& plan,
                          const ReplanOptions& options);

/// Options of makeWay: where it looks for a place to wait.
struct MakeWayOptions {
  /// Distances tried from the splice point, metres, nearest first.
  std::vector<double> radii_m = {1.0, 1.5, 2.0, 3.0, 4.0, 6.0};
  /// Directions tried at each distance: this many about the vertical, level.
  int headings = 12;
};

/// Where stopping would leave the vehicle in the way (inside `needed`: the paths other vehicles
/// still have to fly and their goals), a short flight from the splice to a hover outside every
/// needed region, clear of the moving obstructions for ever and of the static map; the nearest
/// such place wins. A vehicle that waits on another's path or goal can deadlock the pair (each
/// waits for the other to leave, as in an antipodal swap); off them, the other passes and the
/// waiting one resumes afterwards (resumeToGoal). kNoClearDetour when no candidate is clear.
ReplanResult makeWay(const ReplanInput& in, const Threats& threats,
                     const std::vector<roadmap::KeepOut>& needed, const ValidityChecker& validity,
                     const PlanOptions& plan, const MakeWayOptions& options = {});

/// True when p lies inside one of the regions.
bool insideAny(const Vec3& p, const std::vector<roadmap::KeepOut>& regions);

/// True when the route polyline after the splice (and the curve) is blocked by the map.
bool routeBlocked(const ReplanInput& in, const ValidityChecker& validity);

}  // namespace swarm::plan
