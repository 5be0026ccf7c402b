#pragma once
/// Cubic B-spline through waypoints by global interpolation, timed within v_max and a_max (the
/// thesis's §3.2 pseudo-control-point construction is thesis_spline.h).

#include <optional>
#include <vector>

#include "swarm/spline/bspline.h"

namespace swarm::spline {

/// Limits and tolerances of the timing step.
struct FitOptions {
  double v_max_mps = 2.0;
  double a_max_mps2 = 2.0;
  int max_timing_iterations = 40;  ///< profile corrections before the final uniform scale
  /// Relative tightness of the refined hull bounds that certify the limits (knot insertion and
  /// subdivision of the derivative curves until the bound is this close to the true maximum).
  double bound_relative_tolerance = 1e-3;
  /// withTimingWaypoints adds points only while 50 Hz position samples (24 B each) over the
  /// profile's duration stay this many times larger than the published trajectory (24 B per
  /// control point, 8 B per knot).
  double min_message_compression = 55.0;
  int max_timing_waypoints_per_segment = 4;  ///< points withTimingWaypoints adds to one segment
  /// Points withTimingWaypoints may add to any path, budget or not: a short hop's message can
  /// never be 50× smaller than its samples, and without them it flies 1.5× slower.
  int free_timing_waypoints = 3;
};

/// Rest-to-rest time-optimal duration along a path of length_m under v_max and a_max, corners
/// ignored: a trapezoidal speed profile, L/v + v/a when L ≥ v²/a, else the triangular 2·√(L/a).
/// The yardstick planned durations are measured against.
double restToRestTimeBound(double length_m, double v_max_mps, double a_max_mps2);

/// The waypoints with a few points added on long segments where the trapezoidal speed profile
/// along the path changes phase (end of acceleration, start of deceleration, and between), so
/// that the interpolating spline can follow the profile instead of one smooth bump per segment.
/// The points lie on the segments (the polyline is unchanged); their number stays within
/// max_timing_waypoints_per_segment per segment and the message budget min_message_compression.
std::vector<Vec3> withTimingWaypoints(const std::vector<Vec3>& waypoints,
                                      const FitOptions& options);

/// The limits a curve is certified to meet: refined hull bounds of its first and second
/// derivative curves (bounds on the true maxima over the whole curve, tight to the tolerance).
struct LimitBounds {
  double speed_mps = 0.0;
  double accel_mps2 = 0.0;
};
/// Certified bounds on max ‖C'(t)‖ and max ‖C''(t)‖ over the whole domain of a cubic curve.
LimitBounds limitBounds(const BSpline& curve, double relative_tolerance);

/// Velocity and acceleration the curve must have at an end (rest: both zero).
struct EndState {
  Vec3 velocity_mps = Vec3::Zero();
  Vec3 acceleration_mps2 = Vec3::Zero();
};

/// Clamped cubic B-spline with knots at the waypoint times t_0..t_n plus one pseudo knot a
/// third into the first and into the last interval. Its n+5 control points are the solution of
/// C(t_i) = Q_i (n+1 rows) and C'(t_0), C''(t_0), C'(t_n), C''(t_n) = the end states (4 rows):
/// a global interpolation solve (not the thesis's geometric §3.2 construction: thesis_spline.h),
/// so the curve passes through every waypoint with C² continuity. times must be strictly
/// increasing.
BSpline interpolateWaypoints(const std::vector<Vec3>& waypoints, const std::vector<double>& times,
                             const EndState& start = {}, const EndState& end = {});

/// Chooses waypoint times so the interpolating spline respects the limits everywhere and flies
/// close to them: the times come from a speed profile along the polyline's arc length
/// (accelerate, cruise at v_max, decelerate; slower at corners), the spline is fitted, and where
/// its certified bounds exceed a limit the profile is lowered locally (less acceleration on the
/// segment for a tangential excess, a lower node speed for a lateral one) and fitted again. A
/// final uniform scale makes the refined hull bounds (limitBounds) ≤ v_max and ≤ a_max: a
/// guarantee for the whole curve. Returns nullopt for fewer than two waypoints or coincident
/// consecutive waypoints.
std::optional<BSpline> fitTimedSpline(const std::vector<Vec3>& waypoints, const FitOptions& options,
                                      double t0 = 0.0, const EndState& start = {},
                                      const EndState& end = {});

/// Same, with the interval durations at least `min_durations_s` (one per waypoint interval):
/// slower passages are asked for by longer durations, which cap the profile's speed on that
/// interval. A moving start (a splice) starts the profile at its speed. With a start at rest the
/// final step is the uniform scale (never to durations shorter than asked for); with a moving
/// start (whose velocity is fixed in m/s) a uniform scale would change that velocity, so the
/// durations are scaled and the spline solved again instead, up to max_timing_iterations times.
/// nullopt when no timing within the limits was found.
std::optional<BSpline> fitTimedSplineWithDurations(const std::vector<Vec3>& waypoints,
                                                   std::vector<double> min_durations_s,
                                                   const FitOptions& options, double t0,
                                                   const EndState& start, const EndState& end);

}  // namespace swarm::spline
