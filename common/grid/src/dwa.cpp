#include "swarm/grid/dwa.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "option_error.h"

namespace swarm::grid {
namespace {

double wrap(double a) { return std::atan2(std::sin(a), std::cos(a)); }

}  // namespace

void DwaOptions::validate() const {
  const char* n = "DwaOptions";
  if (!(v_max_mps > 0.0)) detail::badOption(n, "v_max_mps", v_max_mps, "> 0");
  if (!(v_min_mps < v_max_mps)) detail::badOption(n, "v_min_mps", v_min_mps, "< v_max_mps");
  if (!(omega_max_radps > 0.0)) detail::badOption(n, "omega_max_radps", omega_max_radps, "> 0");
  if (!(a_max_mps2 > 0.0)) detail::badOption(n, "a_max_mps2", a_max_mps2, "> 0");
  if (!(alpha_max_radps2 > 0.0)) detail::badOption(n, "alpha_max_radps2", alpha_max_radps2, "> 0");
  if (!(dt_s > 0.0)) detail::badOption(n, "dt_s", dt_s, "> 0");
  if (!(horizon_s >= dt_s)) detail::badOption(n, "horizon_s", horizon_s, ">= dt_s");
  if (v_samples < 2) detail::badOption(n, "v_samples", v_samples, ">= 2");
  if (omega_samples < 2) detail::badOption(n, "omega_samples", omega_samples, ">= 2");
  if (!(alpha >= 0.0)) detail::badOption(n, "alpha", alpha, ">= 0");
  if (!(beta >= 0.0)) detail::badOption(n, "beta", beta, ">= 0");
  if (!(gamma >= 0.0)) detail::badOption(n, "gamma", gamma, ">= 0");
  if (!(r_s_m > 0.0)) detail::badOption(n, "r_s_m", r_s_m, "> 0");
  if (!(min_clearance_m > 0.0)) detail::badOption(n, "min_clearance_m", min_clearance_m, "> 0");
}

DwaState dwaPropagate(const DwaState& s, double v, double omega, double dt) {
  DwaState n = s;
  if (std::abs(omega) < 1e-9) {
    n.position_m += Vec3(std::cos(s.yaw_rad), std::sin(s.yaw_rad), 0.0) * (v * dt);
  } else {
    const double r = v / omega;
    n.position_m += Vec3(r * (std::sin(s.yaw_rad + omega * dt) - std::sin(s.yaw_rad)),
                         r * (std::cos(s.yaw_rad) - std::cos(s.yaw_rad + omega * dt)), 0.0);
  }
  n.yaw_rad = wrap(s.yaw_rad + omega * dt);
  n.v_mps = v;
  n.omega_radps = omega;
  return n;
}

Vec3 lookaheadPoint(const std::vector<Vec3>& path_m, const Vec3& p_m, double lookahead_m) {
  if (path_m.empty()) return p_m;
  std::size_t best_seg = 0;
  double best_t = 0.0, best_d = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i + 1 < path_m.size(); ++i) {
    const Vec3 ab = path_m[i + 1] - path_m[i];
    const double l2 = ab.squaredNorm();
    const double t = l2 > 0.0 ? std::clamp((p_m - path_m[i]).dot(ab) / l2, 0.0, 1.0) : 0.0;
    const double d = (path_m[i] + t * ab - p_m).norm();
    if (d < best_d) {
      best_d = d;
      best_seg = i;
      best_t = t;
    }
  }
  double left = lookahead_m;
  Vec3 q = path_m[best_seg] +
           best_t * (path_m[std::min(best_seg + 1, path_m.size() - 1)] - path_m[best_seg]);
  for (std::size_t i = best_seg; i + 1 < path_m.size(); ++i) {
    const double seg = (path_m[i + 1] - q).norm();
    if (seg >= left) return q + (path_m[i + 1] - q) * (left / seg);
    left -= seg;
    q = path_m[i + 1];
  }
  return path_m.back();
}

DwaCost dwaCost(const std::vector<DwaState>& trajectory, double v, const Vec3& goal_m,
                const DistanceField& field, const RiskMap& risk, const DwaOptions& o) {
  DwaCost c;
  if (trajectory.empty()) return c;
  const Vec3 d = goal_m - trajectory.back().position_m;
  c.to_goal = std::hypot(d.x(), d.y());
  for (const DwaState& s : trajectory) {
    const double r = field.interpolate(s.position_m);
    c.clearance =
        std::max(c.clearance, clearanceCost(risk.probabilityAt(s.position_m), r, o.r_s_m));
  }
  c.velocity = o.v_max_mps - v;
  c.g = o.alpha * c.to_goal + o.beta * c.clearance + o.gamma * c.velocity;
  return c;
}

DwaCommand dwaStep(const DwaState& state, const Vec3& goal_m, const DistanceField& field,
                   const RiskMap& risk, const DwaOptions& o) {
  o.validate();
  const double v_lo = std::max(o.v_min_mps, state.v_mps - o.a_max_mps2 * o.dt_s);
  const double v_hi = std::min(o.v_max_mps, state.v_mps + o.a_max_mps2 * o.dt_s);
  const double w_lo = std::max(-o.omega_max_radps, state.omega_radps - o.alpha_max_radps2 * o.dt_s);
  const double w_hi = std::min(o.omega_max_radps, state.omega_radps + o.alpha_max_radps2 * o.dt_s);
  const int steps = static_cast<int>(std::ceil(o.horizon_s / o.dt_s - 1e-9));
  DwaCommand best;
  best.score = std::numeric_limits<double>::infinity();
  std::vector<DwaState> trajectory;
  for (int i = 0; i < o.v_samples; ++i) {
    const double v = v_lo + (v_hi - v_lo) * i / (o.v_samples - 1);
    for (int j = 0; j < o.omega_samples; ++j) {
      const double w = w_lo + (w_hi - w_lo) * j / (o.omega_samples - 1);
      trajectory.assign(1, state);
      double clearance = field.interpolate(state.position_m);
      bool collides = false;
      for (int k = 0; k < steps; ++k) {
        trajectory.push_back(dwaPropagate(trajectory.back(), v, w, o.dt_s));
        clearance = std::min(clearance, field.interpolate(trajectory.back().position_m));
        collides = collides || risk.probabilityAt(trajectory.back().position_m) >= 1.0;
      }
      if (collides || clearance < o.min_clearance_m) continue;
      if (std::abs(v) >
          std::sqrt(2.0 * std::max(0.0, clearance - o.min_clearance_m) * o.a_max_mps2)) {
        continue;
      }
      const DwaCost c = dwaCost(trajectory, v, goal_m, field, risk, o);
      if (c.g < best.score) {
        best.score = c.g;
        best.v_mps = v;
        best.omega_radps = w;
        best.admissible = true;
      }
    }
  }
  if (!best.admissible) {
    best.v_mps = std::clamp(0.0, v_lo, v_hi);
    best.omega_radps = 0.0;
    best.score = 0.0;
  }
  return best;
}

}  // namespace swarm::grid
