#include "swarm/conflict/conflict.h"

#include <algorithm>
#include <cmath>

namespace swarm::conflict {

Vec3 TimedCurve::positionAt(double t_abs) const { return curve->eval(t_abs - start_sim_s); }

TimedCurve makeTimedCurve(const spline::BSpline& curve, double start_sim_s) {
  return TimedCurve{&curve, start_sim_s, curve.derivativeCurve().hullNormBound()};
}

SeparationReport checkSeparation(const TimedCurve& a, const TimedCurve& b, double required_m,
                                 const CheckOptions& options) {
  SeparationReport r;
  const double t0 = std::max(options.from_sim_s, std::min(a.beginTime(), b.beginTime()));
  const double t1 = std::max(t0, std::min(options.until_sim_s, std::max(a.endTime(), b.endTime())));
  const double v_sum = std::max(a.speed_bound_mps + b.speed_bound_mps, 1e-9);
  const double min_step = options.tolerance_m / v_sum;
  r.min_separation_m = std::numeric_limits<double>::infinity();
  double t = t0;
  while (true) {
    const Vec3 pa = a.positionAt(t);
    const Vec3 pb = b.positionAt(t);
    const double d = (pa - pb).norm();
    if (d < r.min_separation_m) {
      r.min_separation_m = d;
      r.t_min_s = t;
    }
    if (undercuts(d, required_m) && !r.t_conflict_s) {
      r.t_conflict_s = t;
      r.p_conflict_a = pa;
      r.p_conflict_b = pb;
      if (options.first_conflict_only) break;
    }
    if (t >= t1) break;
    // Guarantee: no time in (t, t + step) has separation below max(required, min − accuracy)
    // (below required alone when only the first conflict is wanted).
    const double target = options.first_conflict_only
                              ? required_m
                              : std::max(required_m, r.min_separation_m - options.min_accuracy_m);
    t = std::min(t1, t + std::max(min_step, (d - target) / v_sum));
  }
  return r;
}

}  // namespace swarm::conflict
