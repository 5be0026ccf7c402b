#pragma once
/// The thesis's own trajectory construction (§3.2): every waypoint stays a control point and two
/// pseudo-control points per waypoint pair make three collinear, equidistant control points
/// around each interior waypoint, which forces the uniform clamped cubic B-spline through it.

#include <optional>
#include <vector>

#include "swarm/spline/bspline.h"
#include "swarm/spline/trajectory_fit.h"

namespace swarm::spline {

/// The 3n − 2 control points W1, a1, b1, W2, a2, b2, …, Wn for n ≥ 2 waypoints (§3.2.1–3.2.4,
/// waypoints numbered from 1 as in the thesis). With L_k = |W_{k+1} − W_k|, e_k its direction
/// and d_k = min(L_{k−1}, L_k)/3 at an interior waypoint:
/// - first pair (§3.2.1): b1 = W2 − d2·e2 on the second segment's extension, a1 at d2 from W1
///   towards b1;
/// - pair from an even waypoint (§3.2.2): on the segment, a_k = W_k + d_k·e_k and
///   b_k = W_{k+1} − d_{k+1}·e_k;
/// - pair from an odd waypoint (§3.2.3): a_k = W_k + d_k·e_{k−1} on the previous segment's
///   extension, b_k = W_{k+1} − d_{k+1}·e_{k+1} on the next segment's extension;
/// - second-last pair (§3.2.4): from an even waypoint as §3.2.2 but b = W_n − (L_{n−1}/3)·e_{n−1};
///   from an odd one, a = W_{n−1} + d_{n−1}·e_{n−2} and b at d_{n−1} from W_n towards a.
/// The thesis finds each point by stepping along the line until the distance is met; these are
/// the exact points that search converges to. Two waypoints (a case the thesis leaves open) get
/// the straight segment's thirds. Requires distinct consecutive waypoints (throws
/// std::invalid_argument otherwise).
std::vector<Vec3> thesisControlPolygon(const std::vector<Vec3>& waypoints);

/// Clamped uniform cubic knot vector for `control_points` ≥ 4 points over [t0_s, t0_s + duration_s]
/// (the thesis uses [0, 10]; Table 4-1's 20 knots for 16 points step 10/13 = 0.769).
std::vector<double> clampedUniformKnots(std::size_t control_points, double t0_s, double duration_s);

/// The thesis spline through `waypoints` over [t0_s, t0_s + duration_s].
BSpline thesisSpline(const std::vector<Vec3>& waypoints, double t0_s, double duration_s);

/// Times at which a thesis spline of `waypoints` waypoints passes them: the ends, and waypoint
/// k (control point 3k − 3) at its knot u_{3k−1}, the middle of its collinear triple.
std::vector<double> thesisWaypointTimes(const BSpline& thesis_spline);

/// The curve before the thesis's knot shift (BSpline::withKnotsShiftedAfterStart) when its knots
/// are a clamped uniform vector so shifted, else the curve itself. The shift moves the first
/// spans by millimetres; ranking by this geometry, every vehicle compares the same paths whether
/// it heard a peer before or after the peer shifted (two mirror-image vehicles stay a tie).
BSpline withoutKnotShift(const BSpline& curve);

/// The thesis spline over the shortest duration its certified bounds (limitBounds) keep within
/// v_max and a_max: with uniform knots speed scales as 1/T and acceleration as 1/T², so one
/// uniform scale is exact. With `duration_s` set, that duration instead (nullopt when it breaks
/// a limit). Like the thesis, it starts and ends moving: at the speed 3·|a1 − W1|/h of its
/// first control leg (h the knot step). nullopt for fewer than two or coincident waypoints.
std::optional<BSpline> fitThesisSpline(const std::vector<Vec3>& waypoints,
                                       const FitOptions& options, double t0_s = 0.0,
                                       std::optional<double> duration_s = std::nullopt);

}  // namespace swarm::spline
