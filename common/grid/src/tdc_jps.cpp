#include "swarm/grid/tdc_jps.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Geometry>

#include "jps_internal.h"
#include "option_error.h"
#include "swarm/core/constants.h"
#include "swarm/grid/moves.h"
#include "swarm/grid/path_utils.h"

namespace swarm::grid {
namespace {

constexpr double kTiny = 1e-12;         // lengths below this count as zero
constexpr double kConeBoundary = 1e-9;  // directions this close to Θ/2 lie on the boundary
constexpr int kHalvings = 3;            // a smoothing step leaving free space is halved so often

/// ρ: share of blocked voxels among those of the (2r+1)³ cube around v that lie inside the grid
/// (so that a one-layer, 2D grid has its in-plane density, not the blocked layers around it).
double density(const OccupancyGrid& grid, const Voxel& v, int r) {
  int blocked = 0, total = 0;
  for (int z = -r; z <= r; ++z) {
    for (int y = -r; y <= r; ++y) {
      for (int x = -r; x <= r; ++x) {
        const Voxel c{v.x + x, v.y + y, v.z + z};
        if (!grid.inside(c)) continue;
        blocked += grid.blocked(c) ? 1 : 0;
        ++total;
      }
    }
  }
  return static_cast<double>(blocked) / total;
}

/// Angle between a direction and T_c, radians.
double angleTo(const Direction& d, const Vec3& t_c) {
  const Vec3 u(d.dx, d.dy, d.dz);
  return std::acos(std::clamp(u.dot(t_c) / (u.norm() * t_c.norm()), -1.0, 1.0));
}

/// One κ_i of Table 1 as c·‖A × B‖/‖A‖³ with A = p[a1] − p[a0] and B = p[b0] − 2p[b1] + p[b2]:
/// inside, ṗ = A/(2h), p̈ = B/h² give c = 4; at the ends ṗ = A/h, p̈ = B/h² give c = 1.
struct CurvatureStencil {
  std::size_t a1, a0, b0, b1, b2;
  double c;
};

CurvatureStencil stencil(std::size_t i, std::size_t n) {
  if (i == 0) return {1, 0, 2, 1, 0, 1.0};
  if (i + 1 == n) return {n - 1, n - 2, n - 1, n - 2, n - 3, 1.0};
  return {i + 1, i - 1, i + 1, i, i - 1, 4.0};
}

/// κ of a stencil; when dkappa_scale ≠ 0 adds dkappa_scale·∂κ/∂p to grad.
double curvature(const std::vector<Vec3>& p, const CurvatureStencil& s, double dkappa_scale,
                 std::vector<Vec3>* grad) {
  const Vec3 a = p[s.a1] - p[s.a0];
  const Vec3 b = p[s.b0] - 2.0 * p[s.b1] + p[s.b2];
  const Vec3 c = a.cross(b);
  const double na = a.norm(), nc = c.norm();
  if (na < kTiny) return 0.0;
  const double kappa = s.c * nc / (na * na * na);
  if (dkappa_scale == 0.0 || grad == nullptr || nc < kTiny) return kappa;
  // ∂‖A×B‖/∂A = (B × C)/‖C‖, ∂‖A×B‖/∂B = (C × A)/‖C‖, ∂‖A‖⁻³/∂A = −3A/‖A‖⁵.
  const Vec3 g_a =
      dkappa_scale * s.c * (b.cross(c) / (nc * na * na * na) - 3.0 * nc * a / std::pow(na, 5.0));
  const Vec3 g_b = dkappa_scale * s.c * c.cross(a) / (nc * na * na * na);
  auto& g = *grad;
  g[s.a1] += g_a;
  g[s.a0] -= g_a;
  g[s.b0] += g_b;
  g[s.b1] -= 2.0 * g_b;
  g[s.b2] += g_b;
  return kappa;
}

}  // namespace

void TdcJpsOptions::validate() const {
  const char* n = "TdcJpsOptions";
  if (!(c1 >= 0.0)) detail::badOption(n, "c1", c1, ">= 0");
  if (!(theta_base_rad >= 0.0)) detail::badOption(n, "theta_base_rad", theta_base_rad, ">= 0");
  if (!(theta_scale_rad_m >= 0.0))
    detail::badOption(n, "theta_scale_rad_m", theta_scale_rad_m, ">= 0");
  if (!(c2_m > 0.0)) detail::badOption(n, "c2_m", c2_m, "> 0");
  if (density_radius_voxels < 1)
    detail::badOption(n, "density_radius_voxels", density_radius_voxels, ">= 1");
  if (!(corner_angle_rad >= 0.0 && corner_angle_rad < kPi))
    detail::badOption(n, "corner_angle_rad", corner_angle_rad, "in [0, pi)");
  if (!(ds_min_m > 0.0)) detail::badOption(n, "ds_min_m", ds_min_m, "> 0");
  if (!(ds_max_m >= ds_min_m)) detail::badOption(n, "ds_max_m", ds_max_m, ">= ds_min_m");
  if (!(corner_range_m > 0.0)) detail::badOption(n, "corner_range_m", corner_range_m, "> 0");
  if (!(alpha >= 0.0)) detail::badOption(n, "alpha", alpha, ">= 0");
  if (!(beta >= 0.0)) detail::badOption(n, "beta", beta, ">= 0");
  if (!(gamma >= 0.0)) detail::badOption(n, "gamma", gamma, ">= 0");
  if (!(lambda >= 0.0)) detail::badOption(n, "lambda", lambda, ">= 0");
  if (!(kappa_max_per_m > 0.0)) detail::badOption(n, "kappa_max_per_m", kappa_max_per_m, "> 0");
  if (!(eta > 0.0)) detail::badOption(n, "eta", eta, "> 0");
  if (!(eta_decay > 0.0 && eta_decay <= 1.0))
    detail::badOption(n, "eta_decay", eta_decay, "in (0, 1]");
  if (k_decay < 1) detail::badOption(n, "k_decay", k_decay, ">= 1");
  if (!(mu >= 0.0 && mu < 1.0)) detail::badOption(n, "mu", mu, "in [0, 1)");
  if (!(j_threshold >= 0.0)) detail::badOption(n, "j_threshold", j_threshold, ">= 0");
  if (!(j_tolerance >= 0.0)) detail::badOption(n, "j_tolerance", j_tolerance, ">= 0");
  if (j_patience < 1) detail::badOption(n, "j_patience", j_patience, ">= 1");
  if (max_iterations < 0) detail::badOption(n, "max_iterations", max_iterations, ">= 0");
  if (!(max_step_m > 0.0)) detail::badOption(n, "max_step_m", max_step_m, "> 0");
  jps.validate();
}

double coneAngle(double target_m, double rho, const TdcJpsOptions& o) {
  return o.c1 * rho * o.theta_base_rad + o.theta_scale_rad_m / (target_m + o.c2_m);
}

std::uint32_t coneSuccessors(std::uint32_t successors, const Vec3& t_c, double theta_rad) {
  if (t_c.norm() < kTiny) return successors;
  const auto& dirs = directions();
  std::uint32_t keep = 0;
  for (std::size_t d = 0; d < dirs.size(); ++d) {
    if (((successors >> d) & 1u) == 0) continue;
    if (angleTo(dirs[d], t_c) < 0.5 * theta_rad - kConeBoundary) keep |= 1u << d;
  }
  return keep;
}

double cornerAngle(const Vec3& p_prev, const Vec3& p, const Vec3& p_next) {
  const Vec3 v1 = p - p_prev, v2 = p_next - p;
  if (v1.norm() < kTiny || v2.norm() < kTiny) return 0.0;
  return std::acos(std::clamp(v1.dot(v2) / (v1.norm() * v2.norm()), -1.0, 1.0));
}

double densifyStep(double angle_rad, const TdcJpsOptions& o) {
  return std::max(o.ds_min_m, o.ds_max_m * (1.0 - 0.8 * std::min(1.0, angle_rad / (kPi / 4))));
}

std::vector<Vec3> densifyCorners(const std::vector<Vec3>& path_m, const TdcJpsOptions& o) {
  if (path_m.size() < 2) return path_m;
  const std::size_t n = path_m.size();
  // Step at each point: that of its corner, or 0 when it is not a corner.
  std::vector<double> corner_step(n, 0.0);
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const double angle = cornerAngle(path_m[i - 1], path_m[i], path_m[i + 1]);
    if (angle > o.corner_angle_rad) corner_step[i] = densifyStep(angle, o);
  }
  std::vector<Vec3> out{path_m.front()};
  auto piece = [&out](const Vec3& from, const Vec3& to, double step) {
    const double len = (to - from).norm();
    if (len < kTiny) return;
    const int parts = std::max(1, static_cast<int>(std::floor(len / step + 1e-9)));
    for (int k = 1; k <= parts; ++k) out.push_back(from + (to - from) * (1.0 * k / parts));
  };
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const Vec3& a = path_m[i];
    const Vec3& b = path_m[i + 1];
    const double len = (b - a).norm();
    if (len < kTiny) continue;
    const Vec3 u = (b - a) / len;
    const double r = std::min(o.corner_range_m, len / 2.0);
    const double r_a = corner_step[i] > 0.0 ? r : 0.0;
    const double r_b = corner_step[i + 1] > 0.0 ? r : 0.0;
    const Vec3 a_end = a + u * r_a, b_begin = b - u * r_b;
    piece(a, a_end, corner_step[i]);
    piece(a_end, b_begin, o.ds_max_m);
    piece(b_begin, b, corner_step[i + 1]);
  }
  return out;
}

SmoothingObjective smoothingObjective(const std::vector<Vec3>& p, const std::vector<Vec3>& p_init,
                                      const TdcJpsOptions& o) {
  const std::size_t n = p.size();
  SmoothingObjective r;
  r.gradient.assign(n, Vec3::Zero());
  r.kappa.assign(n, 0.0);
  if (n < 3) return r;
  for (std::size_t i = 0; i < n; ++i) r.kappa[i] = curvature(p, stencil(i, n), 0.0, nullptr);
  // ∂(αJ_c + βJ_cs)/∂κ_i, then the chain rule through each κ_i.
  for (std::size_t i = 0; i < n; ++i) {
    const double over = std::max(r.kappa[i] - o.kappa_max_per_m, 0.0);
    r.j_c += over * over;
    double dj = o.alpha * 2.0 * over;
    if (i + 1 < n) {
      const double step = r.kappa[i + 1] - r.kappa[i];
      r.j_cs += step * step;
      dj -= o.beta * 2.0 * step;
    }
    if (i > 0) dj += o.beta * 2.0 * (r.kappa[i] - r.kappa[i - 1]);
    curvature(p, stencil(i, n), dj, &r.gradient);
  }
  // J_ps = Σ ‖B_i‖²/h_i⁴, h_i = ½(‖e1‖ + ‖e2‖), e1 = p_i − p_{i−1}, e2 = p_{i+1} − p_i.
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const Vec3 e1 = p[i] - p[i - 1], e2 = p[i + 1] - p[i];
    const double h = 0.5 * (e1.norm() + e2.norm());
    if (e1.norm() < kTiny || e2.norm() < kTiny) continue;
    const Vec3 b = e2 - e1;
    const double h4 = std::pow(h, 4.0);
    r.j_ps += b.squaredNorm() / h4;
    const Vec3 g_b = o.gamma * 2.0 * b / h4;
    const double g_h = -o.gamma * 4.0 * b.squaredNorm() / (h4 * h);
    const Vec3 u1 = e1.normalized(), u2 = e2.normalized();
    r.gradient[i + 1] += g_b + g_h * 0.5 * u2;
    r.gradient[i] += -2.0 * g_b + g_h * 0.5 * (u1 - u2);
    r.gradient[i - 1] += g_b - g_h * 0.5 * u1;
  }
  for (std::size_t i = 0; i < n; ++i) {
    r.j_de += (p[i] - p_init[i]).squaredNorm();
    r.gradient[i] += o.lambda * 2.0 * (p[i] - p_init[i]);
  }
  r.gradient.front().setZero();
  r.gradient.back().setZero();
  r.j = o.alpha * r.j_c + o.beta * r.j_cs + o.gamma * r.j_ps + o.lambda * r.j_de;
  return r;
}

double learningRate(double eta_previous, int k, const TdcJpsOptions& o) {
  return k > 0 && k >= o.k_decay ? o.eta_decay * eta_previous : eta_previous;
}

SmoothingConvergence::SmoothingConvergence(const TdcJpsOptions& o)
    : j_threshold_(o.j_threshold), j_tolerance_(o.j_tolerance), j_patience_(o.j_patience) {}

bool SmoothingConvergence::converged(double j) {
  if (j < j_threshold_) return true;
  flat_ = std::abs(j_previous_ - j) < j_tolerance_ ? flat_ + 1 : 0;
  j_previous_ = j;
  return flat_ >= j_patience_;
}

std::vector<Vec3> smoothPath(const OccupancyGrid& grid, const std::vector<Vec3>& p_init,
                             const TdcJpsOptions& o, int* iterations, std::size_t* rejected_moves) {
  o.validate();
  std::vector<Vec3> p = p_init;
  std::size_t rejected = 0;
  int k = 0;
  if (p.size() >= 3) {
    std::vector<Vec3> delta(p.size(), Vec3::Zero());  // Δp^(k−1)
    double eta = o.eta;
    SmoothingConvergence convergence(o);
    for (; k < o.max_iterations; ++k) {
      eta = learningRate(eta, k, o);
      const SmoothingObjective obj = smoothingObjective(p, p_init, o);
      if (convergence.converged(obj.j)) break;
      for (std::size_t i = 1; i + 1 < p.size(); ++i) {
        Vec3 step = -eta * obj.gradient[i] + o.mu * delta[i];
        if (step.norm() > o.max_step_m) step *= o.max_step_m / step.norm();
        // A step that leaves free space is halved up to kHalvings times, then refused.
        bool moved = false;
        for (int h = 0; h <= kHalvings && !moved; ++h, step *= 0.5) {
          const Vec3 q = p[i] + step;
          if (segmentFree(grid, p[i - 1], q) && segmentFree(grid, q, p[i + 1])) {
            p[i] = q;
            delta[i] = step;
            moved = true;
          }
        }
        if (!moved) {
          delta[i].setZero();
          ++rejected;
        }
      }
    }
  }
  if (iterations != nullptr) *iterations = k;
  if (rejected_moves != nullptr) *rejected_moves = rejected;
  return p;
}

SearchResult tdcJpsSearch(const OccupancyGrid& grid, const Voxel& start, const Voxel& goal,
                          const TdcJpsOptions& options) {
  options.validate();
  const auto& dirs = directions();
  const double voxel = grid.voxelSize();
  const detail::SuccessorFilter cone = [&](std::size_t, const Voxel& v, std::uint32_t succ) {
    const Vec3 t_c(goal.x - v.x, goal.y - v.y, goal.z - v.z);  // T_c = G − p_c, voxels
    if (t_c.norm() < kTiny || succ == 0) return succ;
    const double theta =
        coneAngle(t_c.norm() * voxel, density(grid, v, options.density_radius_voxels), options);
    const std::uint32_t keep = coneSuccessors(succ, t_c, theta);
    if (keep != 0) return keep;
    std::size_t closest = 0;
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t d = 0; d < dirs.size(); ++d) {
      if (((succ >> d) & 1u) != 0 && angleTo(dirs[d], t_c) < best) {
        best = angleTo(dirs[d], t_c);
        closest = d;
      }
    }
    return static_cast<std::uint32_t>(1u << closest);
  };
  return detail::jpsFiltered(grid, start, goal, options.jps, astarPriority(), cone);
}

TdcJpsResult tdcJps(const OccupancyGrid& grid, const Vec3& start_m, const Vec3& goal_m,
                    const TdcJpsOptions& options) {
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
  r.search = tdcJpsSearch(grid, *s, *t, options);
  if (r.search.status != PlanStatus::kOk) return r;
  const std::vector<Vec3> turning = toWorld(grid, turningPoints(r.search.path), start_m, goal_m);
  r.reconstructed_m = shortcut(grid, turning);
  r.densified_m = densifyCorners(r.reconstructed_m, options);
  r.smoothed_m = smoothPath(grid, r.densified_m, options, &r.iterations, &r.rejected_moves);
  return r;
}

}  // namespace swarm::grid
