#pragma once
/// Risk map of the MDP path-planning paper: every cell carries a collision probability, and
/// Dijkstra / A* search the cost that combines length, risk and clearance.

#include <vector>

#include "swarm/grid/distance_field.h"
#include "swarm/grid/search.h"

namespace swarm::grid {

/// Options of the risk map and its searches.
struct RiskMapOptions {
  double sigma_m = 1.0;           ///< p(c) = exp(−d(c)²/(2σ²)), d = obstacle distance
  double risk_weight = 10.0;      ///< w_r of the cell cost factor 1 + w_r·p + w_c·k
  double clearance_weight = 1.0;  ///< w_c, weight of the clearance cost cost_c (Eq. 9)
  double r_s_m = 1.0;             ///< r_s, the UAV's safe boundary of Eq. 9
  double goal_gain = 1.0;         ///< k_g: f = g + k_g·h; ≤ 1 keeps A* optimal on this cost
  /// Throws std::invalid_argument naming the bad field and value.
  void validate() const;
};

/// Cost of clearance, Eq. 9 of the MDP paper: cost_c = P_c(s)·100/r when r < r_s, else
/// P_c(s)·1/r, r being the distance (metres) from the cell to the nearest obstacle.
/// The paper's P_c(s) is a given (random or surveyed) risk map; here it comes from the geometry
/// as exp(−r²/(2σ²)) (RiskMap), since the project's worlds have shapes, not risk surveys.
double clearanceCost(double p_c, double r_m, double r_s_m);

/// Collision probability and cost factor per cell. Immutable; thread-safe to read.
class RiskMap {
 public:
  RiskMap(const OccupancyGrid& grid, const DistanceField& field, const RiskMapOptions& options);
  /// p(c) ∈ [0, 1]: 1 in blocked cells, exp(−d²/(2σ²)) elsewhere.
  double probability(const Voxel& v) const;
  /// P_c of the voxel holding world point p_m (1 outside the grid).
  double probabilityAt(const Vec3& p_m) const;
  /// Cost of entering cell idx (padded index) by a move of length `move_len`:
  /// move_len·(1 + w_r·p + w_c·cost_c). Always ≥ move_len, so octile·1 stays admissible.
  double enterCost(std::size_t idx, double move_len) const { return move_len * factor_[idx]; }
  const RiskMapOptions& options() const { return options_; }

 private:
  const OccupancyGrid* grid_;
  RiskMapOptions options_;
  std::vector<double> probability_;  // padded index
  std::vector<double> factor_;       // padded index
};

/// Dijkstra (use_heuristic = false) or A* with f = g + k_g·h on the risk cost.
SearchResult riskSearch(const OccupancyGrid& grid, const RiskMap& risk, const Voxel& start,
                        const Voxel& goal, bool use_heuristic);

/// Cost-to-go of every cell (padded index) to `goal` on the risk cost: the value function of the
/// deterministic MDP of the risk map, by a reverse Dijkstra (moves are symmetric). +∞ where the
/// goal is unreachable or the cell blocked.
std::vector<double> costToGo(const OccupancyGrid& grid, const RiskMap& risk, const Voxel& goal);

/// Sum over a voxel path of the risk costs of its moves.
double riskPathCost(const OccupancyGrid& grid, const RiskMap& risk, const std::vector<Voxel>& path);

}  // namespace swarm::grid
