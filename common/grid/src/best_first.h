#pragma once
/// The best-first search loop shared by A*, Dijkstra and the risk-map planners.

#include <algorithm>
#include <array>
#include <limits>
#include <queue>
#include <stdexcept>
#include <utility>
#include <vector>

#include "node_table.h"
#include "swarm/grid/moves.h"
#include "swarm/grid/search.h"

namespace swarm::grid::detail {

/// Initial capacity of an open list: most queries never reallocate it.
inline constexpr std::size_t kOpenReserve = 1024;

/// Throws std::length_error when a grid has more cells than 32-bit node links can address.
inline void checkAddressable(const OccupancyGrid& grid) {
  if (grid.cellCount() >= std::numeric_limits<std::uint32_t>::max()) {
    throw std::length_error("grid search: more than 2^32 cells");
  }
}

/// Start/goal checks common to every planner; kOk when both are free voxels.
inline PlanStatus checkEndpoints(const OccupancyGrid& grid, const Voxel& start, const Voxel& goal) {
  if (grid.blocked(start)) return PlanStatus::kStartInCollision;
  if (grid.blocked(goal)) return PlanStatus::kGoalInCollision;
  return PlanStatus::kOk;
}

/// Parent chain from the goal back to the start, returned start first.
inline std::vector<Voxel> reconstruct(const OccupancyGrid& grid, NodeTable& nodes,
                                      std::size_t goal_idx) {
  std::vector<Voxel> path;
  for (std::uint32_t i = static_cast<std::uint32_t>(goal_idx); i != kNoParent;
       i = nodes.at(i).parent) {
    path.push_back(grid.voxelOf(i));
  }
  std::reverse(path.begin(), path.end());
  return path;
}

/// Best-first search with f = priority(g, h_scale·octile). EdgeCost(to_idx, dir) gives the
/// cost of entering cell to_idx by move dir (+∞ forbids it); it must be ≥ h_scale times the
/// move length for the search to stay optimal with the A* priority.
template <typename EdgeCost>
SearchResult bestFirst(const OccupancyGrid& grid, const Voxel& start, const Voxel& goal,
                       Priority priority, double h_scale, const EdgeCost& edge_cost) {
  SearchResult result;
  result.status = checkEndpoints(grid, start, goal);
  if (result.status != PlanStatus::kOk) return result;
  result.status = PlanStatus::kNoPath;
  checkAddressable(grid);
  if (priority.kind == Priority::Kind::kAdaptive) {
    priority.horizon = std::max(1e-9, h_scale * euclideanDistance(start, goal));
  }
  const auto& dirs = directions();
  const auto& footprint = moveFootprints();
  std::array<std::ptrdiff_t, kDirectionCount> off{};
  for (std::size_t d = 0; d < off.size(); ++d) {
    off[d] = grid.offset(dirs[d].dx, dirs[d].dy, dirs[d].dz);
  }
  const bool reopen = priority.admissible();
  NodeTable nodes(grid.cellCount());
  std::vector<OpenEntry> open_storage;
  open_storage.reserve(kOpenReserve);
  std::priority_queue<OpenEntry, std::vector<OpenEntry>, OpenOrder> open(OpenOrder{},
                                                                         std::move(open_storage));
  const auto s = static_cast<std::uint32_t>(grid.index(start));
  const auto t = static_cast<std::uint32_t>(grid.index(goal));
  nodes.at(s).g = 0.0;
  open.push({priority(0.0, h_scale * octileDistance(start, goal)), 0.0, s, 0});
  while (!open.empty()) {
    const OpenEntry e = open.top();
    open.pop();
    SearchNode& n = nodes.at(e.idx);
    if (e.g > n.g || n.expanded != 0) continue;
    if (e.idx == t) {
      result.status = PlanStatus::kOk;
      result.cost = n.g;
      result.path = reconstruct(grid, nodes, t);
      return result;
    }
    n.expanded = 1;
    ++result.expansions;
    const Voxel v = grid.voxelOf(e.idx);
    const std::uint32_t mask = grid.neighbourhoodMask(e.idx);
    for (std::size_t d = 0; d < dirs.size(); ++d) {
      if ((mask & footprint[d]) != 0) continue;
      const auto j = static_cast<std::uint32_t>(static_cast<std::ptrdiff_t>(e.idx) + off[d]);
      const double c = edge_cost(j, static_cast<int>(d));
      if (!(c < std::numeric_limits<double>::infinity())) continue;
      const double g = e.g + c;
      SearchNode& m = nodes.at(j);
      if (g < m.g && (m.expanded == 0 || reopen)) {
        m.g = g;
        m.parent = e.idx;
        m.expanded = 0;
        const Voxel w{v.x + dirs[d].dx, v.y + dirs[d].dy, v.z + dirs[d].dz};
        open.push({priority(g, h_scale * octileDistance(w, goal)), g, j, 0});
      }
    }
  }
  return result;
}

}  // namespace swarm::grid::detail
