#pragma once
/// Time scaling of a trajectory: same path, different timing (the thesis's idea, §3.3; its own
/// knot edit is BSpline::withKnotsShiftedAfterStart).

#include "swarm/spline/bspline.h"

namespace swarm::spline {

/// Stretches the knot vector about tBegin so the point the vehicle reached at knot time
/// `t_point` is reached `delay_s` later: u' = u_0 + s·(u − u_0) with
/// s = (t_point − u_0 + delay_s)/(t_point − u_0). Geometry is unchanged; s ≥ 1 only lowers speeds
/// (÷s) and accelerations (÷s²), so the limits keep holding. Requires t_point > tBegin and
/// delay_s ≥ 0 (throws std::invalid_argument otherwise).
BSpline delayPassage(const BSpline& s, double t_point, double delay_s);

/// Stretch factor delayPassage uses.
double stretchFactorFor(const BSpline& s, double t_point, double delay_s);

}  // namespace swarm::spline
