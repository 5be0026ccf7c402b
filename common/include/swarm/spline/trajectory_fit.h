#pragma once
/// Cubic B-spline through waypoints with pseudo-control points, timed within v_max and a_max.

#include <optional>
#include <vector>

#include "swarm/spline/bspline.h"

namespace swarm::spline {

/// Limits and tolerances of the timing step.
struct FitOptions {
  double v_max_mps = 2.0;
  double a_max_mps2 = 2.0;
  int max_timing_iterations = 40;  ///< local stretching rounds before the final uniform scale
};

/// Velocity and acceleration the curve must have at an end (rest: both zero).
struct EndState {
  Vec3 velocity_mps = Vec3::Zero();
  Vec3 acceleration_mps2 = Vec3::Zero();
};

/// Clamped cubic B-spline with knots at the waypoint times t_0..t_n plus one pseudo knot a
/// third into the first and into the last interval. Its n+5 control points are the solution of
/// C(t_i) = Q_i (n+1 rows) and C'(t_0), C''(t_0), C'(t_n), C''(t_n) = the end states (4 rows):
/// the interior control points lie off the path (the thesis' pseudo-control points, §3.2) so the
/// curve passes through every waypoint with C² continuity. times must be strictly increasing.
BSpline interpolateWaypoints(const std::vector<Vec3>& waypoints, const std::vector<double>& times,
                             const EndState& start = {}, const EndState& end = {});

/// Chooses waypoint times so the interpolating spline respects the limits everywhere: starts from
/// the distance/v_max lower bound, stretches each interval whose nearby velocity or acceleration
/// control points exceed the limits, and ends with one uniform scale so that the hull bounds
/// max‖V_i‖ ≤ v_max and max‖A_i‖ ≤ a_max hold (a guarantee for the whole curve).
/// Returns nullopt for fewer than two waypoints or coincident consecutive waypoints.
std::optional<BSpline> fitTimedSpline(const std::vector<Vec3>& waypoints, const FitOptions& options,
                                      double t0 = 0.0, const EndState& start = {},
                                      const EndState& end = {});

/// Same, starting from the interval durations `min_durations_s` (one per waypoint interval,
/// each at least the distance/v_max bound) instead of the fastest timing: slower passages are
/// asked for by longer durations. With a start at rest the final step is the uniform scale;
/// with a moving start (a splice, whose velocity is fixed in m/s) a uniform scale would change
/// that velocity, so the durations are scaled and the spline solved again instead, up to
/// max_timing_iterations times. nullopt when no timing within the limits was found.
std::optional<BSpline> fitTimedSplineWithDurations(const std::vector<Vec3>& waypoints,
                                                   std::vector<double> min_durations_s,
                                                   const FitOptions& options, double t0,
                                                   const EndState& start, const EndState& end);

}  // namespace swarm::spline
