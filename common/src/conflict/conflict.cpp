#include "swarm/conflict/conflict.h"

#include <algorithm>
#include <cmath>

namespace swarm::conflict {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// A piece where the curve stands still at p.
SpacetimeBox hold(double t0, double t1, const Vec3& p) { return {t0, t1, {p, p}, 0.0}; }

}  // namespace

double Box::gapTo(const Box& o) const {
  return (lo - o.hi).cwiseMax(o.lo - hi).cwiseMax(0.0).norm();
}

Box controlPointBox(const spline::BSpline& c, std::size_t first, std::size_t last) {
  const std::vector<Vec3>& P = c.controlPoints();
  Box b{P[first], P[first]};
  for (std::size_t i = first + 1; i < last; ++i) {
    b.lo = b.lo.cwiseMin(P[i]);
    b.hi = b.hi.cwiseMax(P[i]);
  }
  return b;
}

Vec3 TimedCurve::positionAt(double t_abs) const { return curve->eval(t_abs - start_sim_s); }

TimedCurve makeTimedCurve(const spline::BSpline& curve, double start_sim_s) {
  return TimedCurve{&curve, start_sim_s};
}

std::vector<SpacetimeBox> spacetimeBoxes(const TimedCurve& c) {
  const spline::BSpline& s = *c.curve;
  const int p = s.degree();
  const std::vector<Vec3>& P = s.controlPoints();
  const std::vector<double>& U = s.knots();
  std::vector<SpacetimeBox> out{hold(-kInf, c.beginTime(), s.eval(s.tBegin()))};
  for (std::size_t k = static_cast<std::size_t>(p); k + 1 < P.size() + 1; ++k) {
    if (!(U[k + 1] > U[k])) continue;
    SpacetimeBox b{c.start_sim_s + U[k], c.start_sim_s + U[k + 1], controlPointBox(s, k - p, k + 1),
                   0.0};
    // Hodograph control points Q_i = p·(P_{i+1} − P_i)/(u_{i+p+1} − u_{i+1}), i = k−p .. k−1.
    for (std::size_t i = k - p; i < k; ++i) {
      const double denom = U[i + p + 1] - U[i + 1];
      if (denom > 0.0)
        b.speed_bound_mps = std::max(b.speed_bound_mps, p * (P[i + 1] - P[i]).norm() / denom);
    }
    out.push_back(b);
  }
  out.push_back(hold(c.endTime(), kInf, s.eval(s.tEnd())));
  return out;
}

SeparationReport checkSeparation(const TimedCurve& a, const TimedCurve& b, double required_m,
                                 const CheckOptions& options) {
  return checkSeparation(a, spacetimeBoxes(a), b, spacetimeBoxes(b), required_m, options);
}

SeparationReport checkSeparation(const TimedCurve& a, const std::vector<SpacetimeBox>& pa,
                                 const TimedCurve& b, const std::vector<SpacetimeBox>& pb,
                                 double required_m, const CheckOptions& options) {
  SeparationReport r;
  if (options.until_sim_s < options.from_sim_s) {
    r.min_separation_m = kInf;  // an empty window: nothing to check
    return r;
  }
  const double t0 = std::max(options.from_sim_s, std::min(a.beginTime(), b.beginTime()));
  const double t1 = std::max(t0, std::min(options.until_sim_s, std::max(a.endTime(), b.endTime())));
  const auto pieceAt = [t0](const std::vector<SpacetimeBox>& p) {
    std::size_t i = 0;
    while (i + 1 < p.size() && p[i].t1_sim_s <= t0) ++i;
    return i;
  };
  std::size_t i = pieceAt(pa), j = pieceAt(pb);
  r.min_separation_m = kInf;
  // Below this separation a point matters: the requirement, or (for the minimum) the running
  // minimum less the accuracy.
  const auto target = [&] {
    return options.first_conflict_only
               ? required_m
               : std::max(required_m, r.min_separation_m - options.min_accuracy_m);
  };
  double t = t0;
  while (true) {
    const double e = std::min({pa[i].t1_sim_s, pb[j].t1_sim_s, t1});
    if (!(pa[i].box.gapTo(pb[j].box) > target())) {
      const double v_sum = std::max(pa[i].speed_bound_mps + pb[j].speed_bound_mps, 1e-9);
      const double min_step = options.tolerance_m / v_sum;
      while (true) {
        const Vec3 qa = a.positionAt(t);
        const Vec3 qb = b.positionAt(t);
        const double d = (qa - qb).norm();
        if (d < r.min_separation_m) {
          r.min_separation_m = d;
          r.t_min_s = t;
        }
        if (undercuts(d, required_m) && !r.t_conflict_s) {
          r.t_conflict_s = t;
          r.p_conflict_a = qa;
          r.p_conflict_b = qb;
          if (options.first_conflict_only) return r;
        }
        if (t >= e) break;
        // Guarantee: no time in (t, t + step) has separation below the target.
        t = std::min(e, t + std::max(min_step, (d - target()) / v_sum));
      }
    }
    if (e >= t1) break;
    t = e;
    if (pa[i].t1_sim_s <= e) ++i;
    if (pb[j].t1_sim_s <= e) ++j;
  }
  return r;
}

}  // namespace swarm::conflict
