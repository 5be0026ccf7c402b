#include "swarm/grid/risk_map.h"

#include <cmath>
#include <limits>
#include <queue>
#include <stdexcept>
#include <string>
#include <utility>

#include "best_first.h"
#include "option_error.h"

namespace swarm::grid {
void RiskMapOptions::validate() const {
  if (!(sigma_m > 0.0)) detail::badOption("RiskMapOptions", "sigma_m", sigma_m, "> 0");
  if (!(risk_weight >= 0.0))
    detail::badOption("RiskMapOptions", "risk_weight", risk_weight, ">= 0");
  if (!(clearance_weight >= 0.0))
    detail::badOption("RiskMapOptions", "clearance_weight", clearance_weight, ">= 0");
  if (!(r_s_m > 0.0)) detail::badOption("RiskMapOptions", "r_s_m", r_s_m, "> 0");
  if (!(goal_gain >= 0.0)) detail::badOption("RiskMapOptions", "goal_gain", goal_gain, ">= 0");
}

double clearanceCost(double p_c, double r_m, double r_s_m) {
  return p_c * (r_m < r_s_m ? 100.0 / r_m : 1.0 / r_m);
}

RiskMap::RiskMap(const OccupancyGrid& grid, const DistanceField& field,
                 const RiskMapOptions& options)
    : grid_(&grid),
      options_(options),
      probability_(grid.cellCount(), 1.0),
      factor_(grid.cellCount(), 1.0) {
  options.validate();
  for (int z = 0; z < grid.nz(); ++z) {
    for (int y = 0; y < grid.ny(); ++y) {
      for (int x = 0; x < grid.nx(); ++x) {
        const Voxel v{x, y, z};
        const std::size_t i = grid.index(v);
        if (grid.blocked(v)) continue;
        const double d = field.metres(v);
        const double p = std::exp(-d * d / (2.0 * options.sigma_m * options.sigma_m));
        probability_[i] = p;
        factor_[i] = 1.0 + options.risk_weight * p +
                     options.clearance_weight * clearanceCost(p, d, options.r_s_m);
      }
    }
  }
}

double RiskMap::probability(const Voxel& v) const {
  return grid_->inside(v) ? probability_[grid_->index(v)] : 1.0;
}

double RiskMap::probabilityAt(const Vec3& p_m) const {
  const auto v = grid_->voxelAt(p_m);
  return v ? probability(*v) : 1.0;
}

SearchResult riskSearch(const OccupancyGrid& grid, const RiskMap& risk, const Voxel& start,
                        const Voxel& goal, bool use_heuristic) {
  const auto& dirs = directions();
  Priority p;
  p.h_weight = use_heuristic ? risk.options().goal_gain : 0.0;
  return detail::bestFirst(grid, start, goal, p, 1.0, [&](std::size_t to, int d) {
    return risk.enterCost(to, dirs[static_cast<std::size_t>(d)].cost);
  });
}

std::vector<double> costToGo(const OccupancyGrid& grid, const RiskMap& risk, const Voxel& goal) {
  std::vector<double> dist(grid.cellCount(), std::numeric_limits<double>::infinity());
  if (grid.blocked(goal)) return dist;
  const auto& dirs = directions();
  const auto& footprint = moveFootprints();
  using Item = std::pair<double, std::size_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  const std::size_t t = grid.index(goal);
  dist[t] = 0.0;
  open.push({0.0, t});
  while (!open.empty()) {
    const auto [d, v] = open.top();
    open.pop();
    if (d > dist[v]) continue;
    const std::uint32_t mask = grid.neighbourhoodMask(v);
    for (std::size_t k = 0; k < dirs.size(); ++k) {
      if ((mask & footprint[k]) != 0) continue;
      const auto u = static_cast<std::size_t>(static_cast<std::ptrdiff_t>(v) +
                                              grid.offset(dirs[k].dx, dirs[k].dy, dirs[k].dz));
      const double nd = d + risk.enterCost(v, dirs[k].cost);  // the move u → v enters v
      if (nd < dist[u]) {
        dist[u] = nd;
        open.push({nd, u});
      }
    }
  }
  return dist;
}

double riskPathCost(const OccupancyGrid& grid, const RiskMap& risk,
                    const std::vector<Voxel>& path) {
  const std::vector<Voxel> full = expandPath(path);
  const auto& dirs = directions();
  double cost = 0.0;
  for (std::size_t i = 1; i < full.size(); ++i) {
    const int d = directionIndex(full[i].x - full[i - 1].x, full[i].y - full[i - 1].y,
                                 full[i].z - full[i - 1].z);
    cost += risk.enterCost(grid.index(full[i]), dirs[static_cast<std::size_t>(d)].cost);
  }
  return cost;
}

}  // namespace swarm::grid
