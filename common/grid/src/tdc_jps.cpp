#include "swarm/grid/tdc_jps.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "jps_internal.h"
#include "option_error.h"
#include "swarm/core/constants.h"
#include "swarm/grid/moves.h"
#include "swarm/grid/path_utils.h"

namespace swarm::grid {
namespace {

/// Share of blocked voxels in the (2r+1)³ cube around v (outside counts as blocked).
double density(const OccupancyGrid& grid, const Voxel& v, int r) {
  int blocked = 0, total = 0;
  for (int z = -r; z <= r; ++z) {
    for (int y = -r; y <= r; ++y) {
      for (int x = -r; x <= r; ++x) {
        blocked += grid.blocked(Voxel{v.x + x, v.y + y, v.z + z}) ? 1 : 0;
        ++total;
      }
    }
  }
  return static_cast<double>(blocked) / total;
}

/// Turning angle at b of the polyline a→b→c, radians.
double turnAngle(const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 u = b - a, w = c - b;
  if (u.norm() < 1e-12 || w.norm() < 1e-12) return 0.0;
  return std::acos(std::clamp(u.dot(w) / (u.norm() * w.norm()), -1.0, 1.0));
}

/// The terms of the smoothing objective J (TDC-JPS smoothing) that belong to point i:
/// its deviation and clearance terms and, for interior points, its curvature and smoothness
/// terms. J is the sum over all points, so a move of point i changes only terms i−1..i+1.
double termAt(const std::vector<Vec3>& p, const std::vector<Vec3>& p0, std::size_t i,
              const DistanceField& field, const TdcJpsOptions& o) {
  double j = o.lambda * (p[i] - p0[i]).squaredNorm() +
             o.beta * std::pow(std::max(0.0, o.clearance_ref_m - field.interpolate(p[i])), 2);
  if (i == 0 || i + 1 == p.size()) return j;
  j += o.gamma * (p[i - 1] - 2.0 * p[i] + p[i + 1]).squaredNorm();
  const double ds = 0.5 * ((p[i] - p[i - 1]).norm() + (p[i + 1] - p[i]).norm());
  if (ds > 1e-9) {
    j += o.alpha *
         std::pow(std::max(0.0, turnAngle(p[i - 1], p[i], p[i + 1]) / ds - o.kappa_max_per_m), 2);
  }
  return j;
}

/// Sum of the terms point i takes part in.
double localObjective(const std::vector<Vec3>& p, const std::vector<Vec3>& p0, std::size_t i,
                      const DistanceField& field, const TdcJpsOptions& o) {
  double j = 0.0;
  for (std::size_t k = (i == 0 ? 0 : i - 1); k <= std::min(i + 1, p.size() - 1); ++k) {
    j += termAt(p, p0, k, field, o);
  }
  return j;
}

/// A segment is acceptable when it passes the line-of-sight test or is an unchanged piece of
/// the free densified path.
bool segmentOk(const OccupancyGrid& grid, const std::vector<Vec3>& p, const std::vector<Vec3>& p0,
               std::size_t i) {
  return (p[i] == p0[i] && p[i + 1] == p0[i + 1]) || segmentFree(grid, p[i], p[i + 1]);
}

}  // namespace

std::vector<Vec3> repairSmoothed(const OccupancyGrid& grid, const std::vector<Vec3>& smoothed_m,
                                 const std::vector<Vec3>& original_m, std::size_t* repaired) {
  std::vector<Vec3> p = smoothed_m;
  std::vector<bool> moved(p.size(), false);
  const std::size_t last = p.size() - 1;
  bool all_ok = false;
  for (int pass = 0; pass < 8 && !all_ok; ++pass) {
    all_ok = true;
    for (std::size_t i = 0; i < last; ++i) {
      if (segmentOk(grid, p, original_m, i)) continue;
      all_ok = false;
      for (std::size_t k : {i, i + 1}) {
        if (k == 0 || k == last) continue;
        p[k] = original_m[k] + 0.5 * (p[k] - original_m[k]);
        moved[k] = true;
      }
    }
  }
  while (!all_ok) {
    all_ok = true;
    for (std::size_t i = 0; i < last; ++i) {
      if (segmentOk(grid, p, original_m, i)) continue;
      all_ok = false;
      p[i] = original_m[i];
      p[i + 1] = original_m[i + 1];
      moved[i] = moved[i + 1] = true;
    }
  }
  if (repaired != nullptr)
    *repaired = static_cast<std::size_t>(std::count(moved.begin(), moved.end(), true));
  return p;
}

void TdcJpsOptions::validate() const {
  if (!(c1 >= 0.0)) detail::badOption("TdcJpsOptions", "c1", c1, ">= 0");
  if (!(theta_base_rad >= 0.0))
    detail::badOption("TdcJpsOptions", "theta_base_rad", theta_base_rad, ">= 0");
  if (!(theta_scale_rad_m >= 0.0))
    detail::badOption("TdcJpsOptions", "theta_scale_rad_m", theta_scale_rad_m, ">= 0");
  if (!(c2_m > 0.0)) detail::badOption("TdcJpsOptions", "c2_m", c2_m, "> 0");
  if (!(theta_min_rad > 0.0 && theta_min_rad <= kPi))
    detail::badOption("TdcJpsOptions", "theta_min_rad", theta_min_rad, "in (0, pi]");
  if (density_radius_voxels < 1)
    detail::badOption("TdcJpsOptions", "density_radius_voxels", density_radius_voxels, ">= 1");
  if (!(densify_angle_rad >= 0.0))
    detail::badOption("TdcJpsOptions", "densify_angle_rad", densify_angle_rad, ">= 0");
  if (!(densify_step_rad > 0.0))
    detail::badOption("TdcJpsOptions", "densify_step_rad", densify_step_rad, "> 0");
  if (!(densify_radius_m > 0.0))
    detail::badOption("TdcJpsOptions", "densify_radius_m", densify_radius_m, "> 0");
  if (!(alpha >= 0.0)) detail::badOption("TdcJpsOptions", "alpha", alpha, ">= 0");
  if (!(beta >= 0.0)) detail::badOption("TdcJpsOptions", "beta", beta, ">= 0");
  if (!(gamma >= 0.0)) detail::badOption("TdcJpsOptions", "gamma", gamma, ">= 0");
  if (!(lambda >= 0.0)) detail::badOption("TdcJpsOptions", "lambda", lambda, ">= 0");
  if (!(kappa_max_per_m > 0.0))
    detail::badOption("TdcJpsOptions", "kappa_max_per_m", kappa_max_per_m, "> 0");
  if (!(clearance_ref_m >= 0.0))
    detail::badOption("TdcJpsOptions", "clearance_ref_m", clearance_ref_m, ">= 0");
  if (!(learning_rate > 0.0))
    detail::badOption("TdcJpsOptions", "learning_rate", learning_rate, "> 0");
  if (!(momentum >= 0.0 && momentum < 1.0))
    detail::badOption("TdcJpsOptions", "momentum", momentum, "in [0, 1)");
  if (iterations < 0) detail::badOption("TdcJpsOptions", "iterations", iterations, ">= 0");
  if (!(max_step_m > 0.0)) detail::badOption("TdcJpsOptions", "max_step_m", max_step_m, "> 0");
  jps.validate();
}

double coneHalfAngle(double target_m, double rho, const TdcJpsOptions& o) {
  const double theta = o.c1 * rho * o.theta_base_rad + o.theta_scale_rad_m / (target_m + o.c2_m);
  return std::clamp(theta, o.theta_min_rad, kPi);
}

std::vector<Vec3> densifyCorners(const std::vector<Vec3>& path_m, const TdcJpsOptions& o) {
  if (path_m.size() < 3) return path_m;
  std::vector<Vec3> out{path_m.front()};
  for (std::size_t i = 1; i + 1 < path_m.size(); ++i) {
    const Vec3& a = path_m[i - 1];
    const Vec3& b = path_m[i];
    const Vec3& c = path_m[i + 1];
    const double theta = turnAngle(a, b, c);
    if (theta <= o.densify_angle_rad) {
      out.push_back(b);
      continue;
    }
    const int n = static_cast<int>(std::ceil(theta / o.densify_step_rad));
    // Stay within a third of each segment so neighbouring corners never overlap.
    const double r_in = std::min(o.densify_radius_m, (b - a).norm() / 3.0);
    const double r_out = std::min(o.densify_radius_m, (c - b).norm() / 3.0);
    const Vec3 u_in = (b - a).normalized(), u_out = (c - b).normalized();
    for (int k = n; k >= 1; --k) out.push_back(b - u_in * (r_in * k / n));
    out.push_back(b);
    for (int k = 1; k <= n; ++k) out.push_back(b + u_out * (r_out * k / n));
  }
  out.push_back(path_m.back());
  return out;
}

std::vector<Vec3> smoothPath(const std::vector<Vec3>& path_m, const DistanceField& field,
                             const TdcJpsOptions& o) {
  o.validate();
  std::vector<Vec3> p = path_m;
  if (p.size() < 3) return p;
  std::vector<Vec3> vel(p.size(), Vec3::Zero());
  const double h = 1e-4;  // central-difference step, metres
  std::vector<Vec3> grad(p.size(), Vec3::Zero());
  for (int it = 0; it < o.iterations; ++it) {
    for (std::size_t i = 1; i + 1 < p.size(); ++i) {
      for (int a = 0; a < 3; ++a) {
        const double keep = p[i][a];
        p[i][a] = keep + h;
        const double jp = localObjective(p, path_m, i, field, o);
        p[i][a] = keep - h;
        const double jm = localObjective(p, path_m, i, field, o);
        p[i][a] = keep;
        grad[i][a] = (jp - jm) / (2.0 * h);
      }
    }
    for (std::size_t i = 1; i + 1 < p.size(); ++i) {
      vel[i] = o.momentum * vel[i] - o.learning_rate * grad[i];
      if (vel[i].norm() > o.max_step_m) vel[i] *= o.max_step_m / vel[i].norm();
      p[i] += vel[i];
    }
  }
  return p;
}

SearchResult tdcJpsSearch(const OccupancyGrid& grid, const Voxel& start, const Voxel& goal,
                          const TdcJpsOptions& options, bool* cone_fallback) {
  options.validate();
  const auto& dirs = directions();
  const double voxel = grid.voxelSize();
  const detail::SuccessorFilter cone = [&](std::size_t, const Voxel& v, std::uint32_t succ) {
    const Vec3 to_target(goal.x - v.x, goal.y - v.y, goal.z - v.z);
    const double dist_m = to_target.norm() * voxel;
    if (dist_m < 1e-12) return succ;
    const double theta =
        coneHalfAngle(dist_m, density(grid, v, options.density_radius_voxels), options);
    if (theta >= kPi) return succ;
    const double cos_theta = std::cos(theta);
    std::uint32_t keep = 0;
    for (std::size_t d = 0; d < dirs.size(); ++d) {
      if (((succ >> d) & 1u) == 0) continue;
      const Vec3 u(dirs[d].dx, dirs[d].dy, dirs[d].dz);
      if (u.dot(to_target) >= cos_theta * u.norm() * to_target.norm()) keep |= 1u << d;
    }
    return keep;
  };
  SearchResult r = detail::jpsFiltered(grid, start, goal, options.jps, astarPriority(), cone);
  if (cone_fallback != nullptr) *cone_fallback = false;
  if (r.status == PlanStatus::kNoPath) {
    const std::size_t pruned_expansions = r.expansions;
    r = jps(grid, start, goal, options.jps);
    r.expansions += pruned_expansions;
    if (cone_fallback != nullptr) *cone_fallback = true;
  }
  return r;
}

TdcJpsResult tdcJps(const OccupancyGrid& grid, const DistanceField& field, const Vec3& start_m,
                    const Vec3& goal_m, const TdcJpsOptions& options) {
  options.validate();
  TdcJpsResult r;
  const auto s = grid.voxelAt(start_m);
  const auto t = grid.voxelAt(goal_m);
  if (!s || grid.blocked(*s)) {
    r.search.status = PlanStatus::kStartInCollision;
    return r;
  }
  if (!t || grid.blocked(*t)) {
    r.search.status = PlanStatus::kGoalInCollision;
    return r;
  }
  r.search = tdcJpsSearch(grid, *s, *t, options, &r.cone_fallback);
  if (r.search.status != PlanStatus::kOk) return r;
  const std::vector<Vec3> turning = toWorld(grid, turningPoints(r.search.path), start_m, goal_m);
  r.reconstructed_m = shortcut(grid, turning);
  r.densified_m = densifyCorners(r.reconstructed_m, options);
  r.smoothed_m = smoothPath(r.densified_m, field, options);
  r.smoothed_m = repairSmoothed(grid, r.smoothed_m, r.densified_m, &r.repaired_points);
  return r;
}

}  // namespace swarm::grid
