#pragma once
/// TDC-JPS (the TDC-JPS paper): JPS with target-direction cone pruning (§3.2), path
/// reconstruction by connectivity (§3.3), dynamic control-point densification (§3.4.1) and
/// momentum gradient descent on J = αJ_c + βJ_cs + γJ_ps + λJ_de (§3.4.2).

#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "swarm/core/types.h"
#include "swarm/grid/occupancy_grid.h"
#include "swarm/grid/search.h"

namespace swarm::grid {

/// Options of TDC-JPS, named by the paper's symbols. The paper gives no values; these are the
/// project's defaults.
struct TdcJpsOptions {
  // §3.2 cone Θ(‖T_c‖, ρ) = c1·ρ·θ_base + θ_scale/(‖T_c‖ + c2).
  double c1 = 5.0;
  double theta_base_rad = 1.5707963267948966;  ///< θ_base (90°)
  double theta_scale_rad_m = 3.0;              ///< θ_scale, rad·m
  double c2_m = 1.0;                           ///< c2, m
  int density_radius_voxels = 2;  ///< ρ = blocked share of the (2r+1)³ cube (inside the grid)
  // §3.4.1 densification.
  double corner_angle_rad = 0.5235987755982988;  ///< corners: angle(i) > π/6
  double ds_min_m = 0.2;                         ///< Δs_min
  double ds_max_m = 1.0;                         ///< Δs_max
  double corner_range_m = 1.5;                   ///< R, the range around a corner
  // §3.4.2 J = α·J_c + β·J_cs + γ·J_ps + λ·J_de.
  double alpha = 0.01;           ///< weight of J_c, curvature violation
  double beta = 0.01;            ///< weight of J_cs, curvature smoothness
  double gamma = 0.002;          ///< weight of J_ps, path smoothness Σ‖p̈_i‖²
  double lambda = 0.5;           ///< weight of J_de, deviation from p^init
  double kappa_max_per_m = 1.0;  ///< κ_max
  double eta = 0.01;             ///< η^(0), the initial learning rate
  double eta_decay = 0.98;  ///< the paper's ρ of the decay η^(k) = ρ·η^(k−1) for k ≥ K_decay
  int k_decay = 50;         ///< K_decay
  double mu = 0.5;          ///< μ, momentum coefficient
  /// Bound on ‖Δp_i‖ per iteration (not in the paper): J is stiff as 1/h³ at densified corners,
  /// so a fixed η that makes progress on the long segments would throw corner points metres away.
  double max_step_m = 0.05;
  double j_threshold = 1e-6;  ///< stop when J falls below this
  double j_tolerance = 1e-3;  ///< ... or |ΔJ| stays below this ...
  int j_patience = 5;         ///< ... for this many consecutive iterations ...
  int max_iterations = 400;   ///< ... or after this many iterations
  JpsOptions jps;
  /// Throws std::invalid_argument naming the bad field and value.
  void validate() const;
};

/// Θ of §3.2 for a node at ‖T_c‖ = target_m from the goal with local obstacle density ρ = rho:
/// c1·ρ·θ_base + θ_scale/(‖T_c‖ + c2), radians, unclamped. Θ is the cone's apex angle.
double coneAngle(double target_m, double rho, const TdcJpsOptions& options);

/// The successors (bit d = direction d of directions()) of `successors` whose direction lies
/// inside the target-direction cone of apex angle Θ around T_c (§3.2).
/// Ambiguity: the paper calls Θ the apex angle but prunes when θ(d_c, T_c) > Θ. Its worked
/// example (T_c = (2/3, 1/3, 2/3), Θ = 90°, 7 candidates of a volumetric-diagonal move, 2
/// kept) is reproduced only by comparing with the half-angle Θ/2 and pruning the boundary
/// (θ ≥ Θ/2 pruned): θ > Θ keeps all 7, θ > Θ/2 keeps 4 ((1,1,0) and (0,1,1) lie at exactly
/// 45°). That reading is used.
std::uint32_t coneSuccessors(std::uint32_t successors, const Vec3& t_c, double theta_rad);

/// The result of TDC-JPS with its intermediate stages, for the benchmark's tables.
struct TdcJpsResult {
  SearchResult search;  ///< cone-pruned JPS (used_deferred: the cone alone lost the goal)
  std::vector<Vec3> reconstructed_m;  ///< after path reconstruction by connectivity (§3.3)
  std::vector<Vec3> densified_m;      ///< P^init, after densification (§3.4.1)
  std::vector<Vec3> smoothed_m;       ///< after gradient descent (§3.4.2)
  int iterations = 0;                 ///< gradient-descent iterations run
  std::size_t rejected_moves = 0;     ///< point updates refused because they left free space
};

/// The search stage alone: JPS whose successors at each expanded node are kept only inside the
/// cone (coneSuccessors), ρ being the node's obstacle density. When the cone keeps none of a
/// node's successors the one closest to T_c is kept (the paper does not say; this keeps the
/// search moving towards the goal). The pruned successors are deferred, not lost: if the cone
/// loses the goal they are searched after all (search.used_deferred), so the planner stays
/// complete.
SearchResult tdcJpsSearch(const OccupancyGrid& grid, const Voxel& start, const Voxel& goal,
                          const TdcJpsOptions& options);

/// Runs TDC-JPS from start to goal (world points inside free voxels).
TdcJpsResult tdcJps(const OccupancyGrid& grid, const Vec3& start_m, const Vec3& goal_m,
                    const TdcJpsOptions& options = {});

/// angle(i) = arccos(v1·v2 / (‖v1‖‖v2‖)), v1 = p_i − p_{i−1}, v2 = p_{i+1} − p_i (§3.4.1).
double cornerAngle(const Vec3& p_prev, const Vec3& p, const Vec3& p_next);

/// step = max(Δs_min, Δs_max·(1 − 0.8·min(1, angle/(π/4)))) (§3.4.1).
double densifyStep(double angle_rad, const TdcJpsOptions& options);

/// Dynamic control-point densification (§3.4.1): within R of a corner (angle(i) > π/6) each
/// segment gets points every `densifyStep` of that corner, elsewhere every Δs_max (each piece
/// split into equal parts no shorter than its step, so no spacing falls below Δs_min but where
/// the input's own segments are shorter — J_ps's 1/h⁴ makes tiny spacings unstable; R is capped
/// at half a segment so two corners' ranges never overlap). Every input point is kept.
std::vector<Vec3> densifyCorners(const std::vector<Vec3>& path_m, const TdcJpsOptions& options);

/// The terms of J (§3.4.2, Table 1) for points p_1..p_N (N ≥ 3):
/// κ_i = ‖ṗ_i × p̈_i‖/‖ṗ_i‖³ with the table's differences, J_c = Σ max(κ_i − κ_max, 0)²,
/// J_cs = Σ_{i=1}^{N−1} (κ_{i+1} − κ_i)² (the paper's sum to N has no κ_{N+1}),
/// J_ps = Σ_{i=2}^{N−1} ‖p̈_i‖², J_de = Σ ‖p_i − p_i^init‖².
struct SmoothingObjective {
  double j = 0.0;              ///< J = αJ_c + βJ_cs + γJ_ps + λJ_de
  double j_c = 0.0;            ///< J_c
  double j_cs = 0.0;           ///< J_cs
  double j_ps = 0.0;           ///< J_ps
  double j_de = 0.0;           ///< J_de
  std::vector<double> kappa;   ///< κ_1..κ_N, 1/m
  std::vector<Vec3> gradient;  ///< ∂J/∂p_i, analytic (zero at the fixed ends)
};

/// J and its analytic gradient at p (the ends are fixed, so their gradient is zero).
/// h_i = ½(‖p_i − p_{i−1}‖ + ‖p_{i+1} − p_i‖) inside; at the ends, where one neighbour is
/// missing, h_1 = ‖p_2 − p_1‖ and h_N = ‖p_N − p_{N−1}‖. κ_i does not depend on h_i (it
/// cancels), J_ps does and its gradient includes ∂h_i/∂p.
SmoothingObjective smoothingObjective(const std::vector<Vec3>& p, const std::vector<Vec3>& p_init,
                                      const TdcJpsOptions& options);

/// η^(k) from η^(k−1) (§3.4.2): ρ·η^(k−1) for k ≥ K_decay, η^(k−1) for 0 < k < K_decay, with
/// ρ = eta_decay; η^(0) = eta. After k ≥ K_decay iterations η^(k) = η^(0)·ρ^(k − K_decay + 1).
double learningRate(double eta_previous, int k, const TdcJpsOptions& options);

/// The first two stopping tests of the descent (§3.4.2), fed J^(k) once per iteration: J below
/// j_threshold, or |J^(k) − J^(k−1)| below j_tolerance for j_patience consecutive iterations
/// ("the change in J is smaller than a tolerance for several iterations"). The third, the
/// iteration limit, bounds smoothPath's loop. Not thread-safe (it counts the flat iterations).
class SmoothingConvergence {
 public:
  /// Tests with the options' j_threshold, j_tolerance and j_patience.
  explicit SmoothingConvergence(const TdcJpsOptions& options);
  /// True when the descent stops at an iteration whose objective is j.
  bool converged(double j);

 private:
  double j_threshold_;
  double j_tolerance_;
  int j_patience_;
  double j_previous_ = std::numeric_limits<double>::infinity();
  int flat_ = 0;  ///< consecutive iterations with |ΔJ| < j_tolerance
};

/// Momentum gradient descent p^(k+1) = p^(k) − η^(k)·∇J + μ·Δp^(k−1) from p^init (§3.4.2) with
/// the decaying η^(k) (learningRate) and the paper's three stopping tests (SmoothingConvergence,
/// max_iterations); Δp is clipped to max_step_m. The ends stay fixed. An update that would make one
/// of the point's two segments leave free space (segmentFree) is halved up to 3 times, then refused
/// (the point keeps its position and loses its momentum), so the result is as free as p^init (the
/// paper optimises without obstacles; the grid's inflation makes free space keep d_safe).
std::vector<Vec3> smoothPath(const OccupancyGrid& grid, const std::vector<Vec3>& p_init,
                             const TdcJpsOptions& options, int* iterations = nullptr,
                             std::size_t* rejected_moves = nullptr);

}  // namespace swarm::grid
