#include "swarm/grid/dynamic_jps.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "option_error.h"
#include "swarm/core/constants.h"
#include "swarm/grid/path_utils.h"

namespace swarm::grid {
namespace {

constexpr double kTiny = 1e-9;  // speeds and lengths below this count as zero

/// Closest point of segment a–b to p, as the parameter t ∈ [0, 1].
double closestParameter(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double l2 = ab.squaredNorm();
  return l2 > 0.0 ? std::clamp((p - a).dot(ab) / l2, 0.0, 1.0) : 0.0;
}

/// Distance from p to the polyline and the index of the nearest segment.
double distanceToPath(const Vec3& p, const std::vector<Vec3>& path, std::size_t* segment) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const double t = closestParameter(p, path[i], path[i + 1]);
    const double d = (path[i] + t * (path[i + 1] - path[i]) - p).norm();
    if (d < best) {
      best = d;
      if (segment != nullptr) *segment = i;
    }
  }
  return best;
}

/// Unit heading (cosθ·cosφ, cosθ·sinφ, sinθ) of the motion model.
Vec3 heading(const MotionState& s) {
  return Vec3(std::cos(s.theta_rad) * std::cos(s.phi_rad),
              std::cos(s.theta_rad) * std::sin(s.phi_rad), std::sin(s.theta_rad));
}

/// n samples evenly across [lo, hi] (the midpoint alone when n = 1).
double sample(double lo, double hi, int k, int n) {
  return n == 1 ? 0.5 * (lo + hi) : lo + (hi - lo) * k / (n - 1);
}

}  // namespace

void DynamicJpsOptions::validate() const {
  const char* n = "DynamicJpsOptions";
  if (!(a0 >= 1.0)) detail::badOption(n, "a0", a0, ">= 1");
  if (!(b0 >= 1.0)) detail::badOption(n, "b0", b0, ">= 1");
  if (!(alpha >= 0.0)) detail::badOption(n, "alpha", alpha, ">= 0");
  if (!(beta >= 0.0)) detail::badOption(n, "beta", beta, ">= 0");
  if (!(gamma >= 0.0)) detail::badOption(n, "gamma", gamma, ">= 0");
  if (!(v_min_mps >= 0.0)) detail::badOption(n, "v_min_mps", v_min_mps, ">= 0");
  if (!(v_max_mps > v_min_mps)) detail::badOption(n, "v_max_mps", v_max_mps, "> v_min_mps");
  if (!(omega_max_radps > 0.0)) detail::badOption(n, "omega_max_radps", omega_max_radps, "> 0");
  if (!(a_v_max_mps2 > 0.0)) detail::badOption(n, "a_v_max_mps2", a_v_max_mps2, "> 0");
  if (!(a_omega_max_radps2 > 0.0))
    detail::badOption(n, "a_omega_max_radps2", a_omega_max_radps2, "> 0");
  if (!(dt_s > 0.0)) detail::badOption(n, "dt_s", dt_s, "> 0");
  if (horizon_steps < 1) detail::badOption(n, "horizon_steps", horizon_steps, ">= 1");
  if (v_samples < 1) detail::badOption(n, "v_samples", v_samples, ">= 1");
  if (omega_samples < 1) detail::badOption(n, "omega_samples", omega_samples, ">= 1");
  if (omega_pitch_samples < 1)
    detail::badOption(n, "omega_pitch_samples", omega_pitch_samples, ">= 1");
  if (!(deviation_scale_m > 0.0))
    detail::badOption(n, "deviation_scale_m", deviation_scale_m, "> 0");
  jps.validate();
}

Priority adaptivePriority(const DynamicJpsOptions& options) {
  Priority p;
  p.kind = Priority::Kind::kAdaptive;
  p.a0 = options.a0;
  p.b0 = options.b0;
  return p;
}

MotionState motionStateFrom(const Vec3& p_m, const Vec3& velocity_mps) {
  MotionState s;
  s.position_m = p_m;
  s.v_mps = velocity_mps.norm();
  if (s.v_mps > kTiny) {
    s.theta_rad = std::asin(std::clamp(velocity_mps.z() / s.v_mps, -1.0, 1.0));
    s.phi_rad = std::atan2(velocity_mps.y(), velocity_mps.x());
  }
  return s;
}

MotionState propagateMotion(const MotionState& s, double v, double omega_theta, double omega_phi,
                            double dt) {
  MotionState n = s;
  n.v_mps = v;
  n.omega_theta_radps = omega_theta;
  n.omega_phi_radps = omega_phi;
  n.position_m += v * dt * heading(s);
  n.theta_rad = s.theta_rad + omega_theta * dt;
  n.phi_rad = s.phi_rad + omega_phi * dt;
  return n;
}

VelocityWindow velocityWindow(const MotionState& s, const DynamicJpsOptions& o) {
  const double dv = o.a_v_max_mps2 * o.dt_s, dw = o.a_omega_max_radps2 * o.dt_s;
  return {s.v_mps - dv,
          s.v_mps + dv,
          s.omega_theta_radps - dw,
          s.omega_theta_radps + dw,
          s.omega_phi_radps - dw,
          s.omega_phi_radps + dw};
}

double limitViolation(double v, double omega_theta, double omega_phi, const DynamicJpsOptions& o) {
  return (std::max(0.0, v - o.v_max_mps) + std::max(0.0, o.v_min_mps - v)) / o.v_max_mps +
         std::max(0.0, std::abs(omega_theta) - o.omega_max_radps) / o.omega_max_radps +
         std::max(0.0, std::abs(omega_phi) - o.omega_max_radps) / o.omega_max_radps;
}

DynamicEvaluation evaluateCandidate(const std::vector<MotionState>& trajectory, double v,
                                    double omega_theta, double omega_phi,
                                    const std::vector<Vec3>& reference,
                                    const DynamicJpsOptions& o) {
  o.validate();
  DynamicEvaluation e;
  if (reference.size() >= 2 && !trajectory.empty()) {
    std::size_t seg = 0;
    distanceToPath(trajectory.back().position_m, reference, &seg);
    const Vec3 dir = reference[seg + 1] - reference[seg];
    if (dir.norm() > kTiny) {
      const double c = std::clamp(heading(trajectory.back()).dot(dir.normalized()), -1.0, 1.0);
      e.heading_change = std::acos(c) / kPi;
    }
    double sum = 0.0;
    for (const MotionState& s : trajectory) sum += distanceToPath(s.position_m, reference, nullptr);
    e.deviation = sum / static_cast<double>(trajectory.size()) / o.deviation_scale_m;
  }
  e.violation = limitViolation(v, omega_theta, omega_phi, o);
  e.score = o.alpha * e.heading_change + o.beta * e.deviation + o.gamma * e.violation;
  return e;
}

std::vector<DynamicCandidate> dynamicWindow(const OccupancyGrid& grid, const MotionState& state,
                                            const std::vector<Vec3>& reference,
                                            const DynamicJpsOptions& o) {
  o.validate();
  const VelocityWindow w = velocityWindow(state, o);
  std::vector<DynamicCandidate> out;
  for (int i = 0; i < o.v_samples; ++i) {
    for (int j = 0; j < o.omega_pitch_samples; ++j) {
      for (int k = 0; k < o.omega_samples; ++k) {
        DynamicCandidate c;
        c.v_mps = sample(w.v_lo, w.v_hi, i, o.v_samples);
        c.omega_theta_radps = sample(w.omega_theta_lo, w.omega_theta_hi, j, o.omega_pitch_samples);
        c.omega_phi_radps = sample(w.omega_phi_lo, w.omega_phi_hi, k, o.omega_samples);
        c.trajectory.push_back(state);
        c.free = true;
        for (int s = 0; s < o.horizon_steps; ++s) {
          c.trajectory.push_back(propagateMotion(c.trajectory.back(), c.v_mps, c.omega_theta_radps,
                                                 c.omega_phi_radps, o.dt_s));
          c.free = c.free && segmentFree(grid, c.trajectory[c.trajectory.size() - 2].position_m,
                                         c.trajectory.back().position_m);
        }
        // The replanned polyline joins the start to the trajectory's end directly.
        c.free = c.free && segmentFree(grid, state.position_m, c.trajectory.back().position_m);
        c.evaluation = evaluateCandidate(c.trajectory, c.v_mps, c.omega_theta_radps,
                                         c.omega_phi_radps, reference, o);
        out.push_back(std::move(c));
      }
    }
  }
  return out;
}

DynamicReplan replanDynamicJps(const OccupancyGrid& grid, const MotionState& state_in,
                               const Vec3& goal_m, const std::vector<Vec3>& previous_m,
                               const DynamicJpsOptions& options) {
  options.validate();
  DynamicReplan r;
  const auto s = grid.voxelAt(state_in.position_m);
  const auto t = grid.voxelAt(goal_m);
  if (!s || grid.blocked(*s)) {
    r.search.status = PlanStatus::kStartInCollision;
    return r;
  }
  if (!t || grid.blocked(*t)) {
    r.search.status = PlanStatus::kGoalInCollision;
    return r;
  }
  const Priority priority = adaptivePriority(options);
  r.search = jps(grid, *s, *t, options.jps, priority);
  if (r.search.status != PlanStatus::kOk) return r;
  const std::vector<Vec3> direct =
      toWorld(grid, turningPoints(r.search.path), state_in.position_m, goal_m);
  r.waypoints_m = direct;
  // Within reach of the window the goal needs no command of its own.
  const double reach =
      (state_in.v_mps + options.a_v_max_mps2 * options.dt_s) * options.dt_s * options.horizon_steps;
  if ((goal_m - state_in.position_m).norm() <= reach) return r;
  MotionState state = state_in;
  if (state.v_mps < kTiny) {  // at rest the heading is that of the new path
    const MotionState along = motionStateFrom(direct[0], direct[1] - direct[0]);
    state.theta_rad = along.theta_rad;
    state.phi_rad = along.phi_rad;
  }
  const std::vector<Vec3>& reference = previous_m.size() >= 2 ? previous_m : direct;
  std::vector<DynamicCandidate> candidates = dynamicWindow(grid, state, reference, options);
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const DynamicCandidate& a, const DynamicCandidate& b) {
                     return a.evaluation.score < b.evaluation.score;
                   });
  for (DynamicCandidate& c : candidates) {
    if (!c.free) continue;
    const Vec3 end = c.trajectory.back().position_m;
    const auto e = grid.voxelAt(end);
    if (!e || grid.blocked(*e)) continue;
    SearchResult tail = jps(grid, *e, *t, options.jps, priority);
    r.search.expansions += tail.expansions;
    if (tail.status != PlanStatus::kOk) continue;
    r.waypoints_m = {state_in.position_m};
    for (const Vec3& p : toWorld(grid, turningPoints(tail.path), end, goal_m)) {
      r.waypoints_m.push_back(p);
    }
    r.search.path = std::move(tail.path);
    r.search.cost = tail.cost;
    r.chosen = std::move(c);
    r.command_found = true;
    break;
  }
  return r;
}

}  // namespace swarm::grid
