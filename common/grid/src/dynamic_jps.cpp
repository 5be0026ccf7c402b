#include "swarm/grid/dynamic_jps.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include "option_error.h"
#include "swarm/core/constants.h"
#include "swarm/grid/path_utils.h"

namespace swarm::grid {
namespace {

double pointToSegment(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double l2 = ab.squaredNorm();
  const double t = l2 > 0.0 ? std::clamp((p - a).dot(ab) / l2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

}  // namespace

void DynamicJpsOptions::validate() const {
  if (!(a0 >= 1.0)) detail::badOption("DynamicJpsOptions", "a0", a0, ">= 1");
  if (!(b0 >= 1.0)) detail::badOption("DynamicJpsOptions", "b0", b0, ">= 1");
  if (!(alpha >= 0.0)) detail::badOption("DynamicJpsOptions", "alpha", alpha, ">= 0");
  if (!(beta >= 0.0)) detail::badOption("DynamicJpsOptions", "beta", beta, ">= 0");
  if (!(gamma >= 0.0)) detail::badOption("DynamicJpsOptions", "gamma", gamma, ">= 0");
  if (!(max_turn_rad > 0.0 && max_turn_rad <= kPi))
    detail::badOption("DynamicJpsOptions", "max_turn_rad", max_turn_rad, "in (0, pi]");
  if (!(deviation_scale_m > 0.0))
    detail::badOption("DynamicJpsOptions", "deviation_scale_m", deviation_scale_m, "> 0");
  jps.validate();
}

Priority adaptivePriority(const DynamicJpsOptions& options) {
  Priority p;
  p.kind = Priority::Kind::kAdaptive;
  p.a0 = options.a0;
  p.b0 = options.b0;
  return p;
}

DynamicEvaluation evaluateCandidate(const std::vector<Vec3>& candidate_m, const MotionState& state,
                                    const std::vector<Vec3>& previous_m,
                                    const DynamicJpsOptions& options) {
  options.validate();
  DynamicEvaluation e;
  if (candidate_m.size() >= 2 && state.velocity_mps.norm() > 1e-9) {
    const Vec3 first = candidate_m[1] - candidate_m[0];
    if (first.norm() > 1e-12) {
      const double c = std::clamp(
          first.dot(state.velocity_mps) / (first.norm() * state.velocity_mps.norm()), -1.0, 1.0);
      e.heading_change = std::acos(c) / kPi;
    }
  }
  if (previous_m.size() >= 2 && !candidate_m.empty()) {
    double sum = 0.0;
    for (const Vec3& p : candidate_m) {
      double best = std::numeric_limits<double>::infinity();
      for (std::size_t i = 1; i < previous_m.size(); ++i) {
        best = std::min(best, pointToSegment(p, previous_m[i - 1], previous_m[i]));
      }
      sum += best;
    }
    e.deviation = sum / static_cast<double>(candidate_m.size()) / options.deviation_scale_m;
  }
  if (candidate_m.size() >= 3) {
    std::size_t over = 0;
    for (std::size_t i = 1; i + 1 < candidate_m.size(); ++i) {
      const std::vector<Vec3> corner{candidate_m[i - 1], candidate_m[i], candidate_m[i + 1]};
      if (maxTurningAngle(corner) > options.max_turn_rad) ++over;
    }
    e.violation = static_cast<double>(over) / static_cast<double>(candidate_m.size() - 2);
  }
  e.score =
      options.alpha * e.heading_change + options.beta * e.deviation + options.gamma * e.violation;
  return e;
}

DynamicReplan replanDynamicJps(const OccupancyGrid& grid, const MotionState& state,
                               const Vec3& goal_m, const std::vector<Vec3>& previous_m,
                               const DynamicJpsOptions& options) {
  options.validate();
  DynamicReplan best;
  const auto s = grid.voxelAt(state.position_m);
  const auto t = grid.voxelAt(goal_m);
  if (!s || grid.blocked(*s)) {
    best.search.status = PlanStatus::kStartInCollision;
    return best;
  }
  if (!t || grid.blocked(*t)) {
    best.search.status = PlanStatus::kGoalInCollision;
    return best;
  }
  DynamicJpsOptions greedy = options;
  greedy.b0 = options.b0 * options.b0;
  const Priority candidates[] = {adaptivePriority(options), astarPriority(),
                                 adaptivePriority(greedy)};
  std::size_t expansions = 0;
  for (int c = 0; c < 3; ++c) {
    SearchResult r = jps(grid, *s, *t, options.jps, candidates[c]);
    expansions += r.expansions;
    if (r.status != PlanStatus::kOk) {
      if (best.candidate < 0) best.search = r;
      continue;
    }
    std::vector<Vec3> w = toWorld(grid, turningPoints(r.path), state.position_m, goal_m);
    const DynamicEvaluation e = evaluateCandidate(w, state, previous_m, options);
    if (best.candidate < 0 || e.score < best.evaluation.score) {
      best.search = std::move(r);
      best.waypoints_m = std::move(w);
      best.evaluation = e;
      best.candidate = c;
    }
  }
  best.search.expansions = expansions;
  return best;
}

}  // namespace swarm::grid
