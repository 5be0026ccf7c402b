#pragma once
/// Separation checks between two timed trajectories.

#include <limits>
#include <optional>
#include <vector>

#include "swarm/spline/bspline.h"

namespace swarm::conflict {

/// How far below a required separation a distance may read and still meet it: rounding of an
/// equal distance (a goal placed exactly the separation from another vehicle's start reads
/// 0.9999999999999996 m of 1 m), never a real approach. The checks and the monitor share it.
constexpr double kSeparationRoundingM = 1e-9;

/// True when d_m falls short of required_m by more than rounding.
inline bool undercuts(double d_m, double required_m) {
  return d_m < required_m - kSeparationRoundingM;
}

/// A spline flown from an absolute start time; before it the vehicle holds at the first
/// point, after it at the last one (a vehicle waits at its start and hovers at its goal).
struct TimedCurve {
  const spline::BSpline* curve = nullptr;
  double start_sim_s = 0.0;  ///< absolute simulated time of knot time 0 (knots are seconds from it)
  Vec3 positionAt(double t_abs) const;
  double beginTime() const { return start_sim_s + curve->tBegin(); }
  double endTime() const { return start_sim_s + curve->tEnd(); }
};

/// The curve flown from start_sim_s.
TimedCurve makeTimedCurve(const spline::BSpline& curve, double start_sim_s);

/// An axis-aligned box.
struct Box {
  Vec3 lo = Vec3::Zero();
  Vec3 hi = Vec3::Zero();
  /// Distance to `o` (0 when they overlap): no point of one is nearer any point of the other.
  double gapTo(const Box& o) const;
};

/// The box of control points [first, last) of c. By the convex hull property it holds the curve
/// wherever only those points act, whatever the knots: over a span, its p + 1 points; over the
/// whole curve, all of them.
Box controlPointBox(const spline::BSpline& c, std::size_t first, std::size_t last);

/// One knot span of a timed curve, or its hold before the start or after the end: the curve lies
/// in the box of the span's control points there and its speed is at most the largest norm of
/// the span's hodograph control points. Together the pieces cover all time.
struct SpacetimeBox {
  double t0_sim_s = 0.0;
  double t1_sim_s = 0.0;
  Box box;
  double speed_bound_mps = 0.0;
};

/// The curve's pieces in time order, from −∞ to +∞ (empty spans left out).
std::vector<SpacetimeBox> spacetimeBoxes(const TimedCurve& c);

/// Result of one pair check.
struct SeparationReport {
  double min_separation_m = 0.0;
  double t_min_s = 0.0;                ///< absolute time of the minimum
  std::optional<double> t_conflict_s;  ///< first time the separation is below the requirement
  Vec3 p_conflict_a = Vec3::Zero();    ///< where a is at t_conflict
  Vec3 p_conflict_b = Vec3::Zero();
  bool inConflict() const { return t_conflict_s.has_value(); }
};

/// Options of the check.
struct CheckOptions {
  double tolerance_m = 1e-3;     ///< a dip below the requirement shallower than this may be missed
  double min_accuracy_m = 0.05;  ///< the reported minimum is within this of the true minimum
  /// Only absolute times in [from_sim_s, until_sim_s] are checked (default: all of them).
  double from_sim_s = -std::numeric_limits<double>::infinity();
  double until_sim_s = std::numeric_limits<double>::infinity();
  /// Only the first conflict is wanted: steps are bounded by the requirement alone, not by the
  /// running minimum, and the check ends at the first conflict, so min_separation_m and t_min_s
  /// are those of the part checked (infinite when every piece was skipped). The conflict
  /// guarantee is unchanged.
  bool first_conflict_only = false;
};

/// Minimum separation of a and b over [min start, max end] (holding before and after), within
/// the options' time window, and the first time it drops below required_m. The time is split
/// where either curve enters a new span (spacetimeBoxes). Where the two boxes lie further apart
/// than what is looked for, the piece is skipped: no point there can come closer. Elsewhere the
/// check never steps over a conflict: from separation d the next possible violation is at least
/// (d − required)/(v̄_a + v̄_b) away, v̄ the pieces' speed bounds, and the step never falls below
/// tolerance/(v̄_a + v̄_b), so a missed dip is shallower than the tolerance. The same rule with the
/// running minimum keeps the reported minimum within min_accuracy_m. An empty window (until before
/// from) checks nothing: no conflict, an infinite minimum.
SeparationReport checkSeparation(const TimedCurve& a, const TimedCurve& b, double required_m,
                                 const CheckOptions& options = {});
/// The same check with each curve's spacetimeBoxes given (one curve checked against many
/// computes its own once).
SeparationReport checkSeparation(const TimedCurve& a, const std::vector<SpacetimeBox>& a_boxes,
                                 const TimedCurve& b, const std::vector<SpacetimeBox>& b_boxes,
                                 double required_m, const CheckOptions& options = {});

}  // namespace swarm::conflict
