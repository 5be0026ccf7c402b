#include "swarm/grid/mcts.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "best_first.h"
#include "option_error.h"
#include "swarm/core/random.h"

namespace swarm::grid {
namespace {

struct TreeNode {
  std::uint32_t cell = 0;
  int first_child = -1;
  int child_count = 0;
  int visits = 0;
  double value_sum = 0.0;
  double reward = 0.0;  ///< reward of the move into this node
  bool terminal = false;
};

/// One online MCTS planner run; holds the grid tables and the seeded generator.
class Mcts {
 public:
  Mcts(const OccupancyGrid& grid, const RiskMap& risk, const Voxel& goal, const MctsOptions& o)
      : grid_(grid),
        risk_(risk),
        o_(o),
        rng_(o.seed),
        dirs_(directions()),
        footprint_(moveFootprints()),
        goal_idx_(static_cast<std::uint32_t>(grid.index(goal))),
        on_path_(grid.cellCount(), 0),
        cost_to_go_(costToGo(grid, risk, goal)) {
    for (std::size_t d = 0; d < off_.size(); ++d) {
      off_[d] = grid.offset(dirs_[d].dx, dirs_[d].dy, dirs_[d].dz);
    }
  }

  void markExecuted(std::uint32_t cell) { on_path_[cell] = 1; }
  /// False when the goal cannot be reached from the cell at all.
  bool reachable(std::uint32_t cell) const { return std::isfinite(cost_to_go_[cell]); }

  /// Grows a tree at `root` and returns the most visited move's target cell (or the root
  /// when no move exists).
  std::uint32_t bestMove(std::uint32_t root, std::size_t* nodes_created) {
    tree_.clear();
    tree_.push_back(TreeNode{root});
    for (int it = 0; it < o_.iterations_per_step; ++it) {
      path_.clear();
      path_.push_back(0);
      double ret = 0.0;
      int n = 0;
      while (tree_[static_cast<std::size_t>(n)].child_count > 0 &&
             !tree_[static_cast<std::size_t>(n)].terminal) {
        n = select(n);
        path_.push_back(n);
        ret += tree_[static_cast<std::size_t>(n)].reward;
      }
      TreeNode& leaf = tree_[static_cast<std::size_t>(n)];
      if (!leaf.terminal && (leaf.visits > 0 || n == 0)) {
        expand(n);
        *nodes_created += static_cast<std::size_t>(tree_[static_cast<std::size_t>(n)].child_count);
        if (tree_[static_cast<std::size_t>(n)].child_count > 0) {
          n = tree_[static_cast<std::size_t>(n)].first_child;
          path_.push_back(n);
          ret += tree_[static_cast<std::size_t>(n)].reward;
        }
      }
      if (!tree_[static_cast<std::size_t>(n)].terminal) {
        ret += rollout(tree_[static_cast<std::size_t>(n)].cell);
      }
      for (int i : path_) {
        tree_[static_cast<std::size_t>(i)].visits += 1;
        tree_[static_cast<std::size_t>(i)].value_sum += ret;
      }
    }
    const TreeNode& r = tree_[0];
    int best = -1;
    for (int c = r.first_child; c >= 0 && c < r.first_child + r.child_count; ++c) {
      const TreeNode& ch = tree_[static_cast<std::size_t>(c)];
      if (best < 0 || ch.visits > tree_[static_cast<std::size_t>(best)].visits ||
          (ch.visits == tree_[static_cast<std::size_t>(best)].visits &&
           mean(ch) > mean(tree_[static_cast<std::size_t>(best)]))) {
        best = c;
      }
    }
    return best < 0 ? root : tree_[static_cast<std::size_t>(best)].cell;
  }

 private:
  static double mean(const TreeNode& n) {
    return n.visits > 0 ? n.value_sum / n.visits : -std::numeric_limits<double>::infinity();
  }

  /// UCT: unvisited children first, then the largest Q/N + c·√(ln N_parent / N).
  int select(int n) const {
    const TreeNode& p = tree_[static_cast<std::size_t>(n)];
    int best = p.first_child;
    double best_score = -std::numeric_limits<double>::infinity();
    for (int c = p.first_child; c < p.first_child + p.child_count; ++c) {
      const TreeNode& ch = tree_[static_cast<std::size_t>(c)];
      if (ch.visits == 0) return c;
      const double score =
          mean(ch) +
          o_.exploration * std::sqrt(std::log(static_cast<double>(p.visits)) / ch.visits);
      if (score > best_score) {
        best_score = score;
        best = c;
      }
    }
    return best;
  }

  void expand(int n) {
    const std::uint32_t cell = tree_[static_cast<std::size_t>(n)].cell;
    const std::uint32_t mask = grid_.neighbourhoodMask(cell);
    const int first = static_cast<int>(tree_.size());
    for (int pass = 0; pass < 2 && static_cast<int>(tree_.size()) == first; ++pass) {
      for (std::size_t d = 0; d < dirs_.size(); ++d) {
        if ((mask & footprint_[d]) != 0) continue;
        const auto to = static_cast<std::uint32_t>(static_cast<std::ptrdiff_t>(cell) + off_[d]);
        if (pass == 0 && on_path_[to] != 0) continue;  // second pass: allow revisits
        TreeNode child{to};
        child.reward = -risk_.enterCost(to, dirs_[d].cost);
        if (to == goal_idx_) {
          child.reward += o_.goal_reward;
          child.terminal = true;
        }
        tree_.push_back(child);
      }
    }
    tree_[static_cast<std::size_t>(n)].first_child = first;
    tree_[static_cast<std::size_t>(n)].child_count = static_cast<int>(tree_.size()) - first;
  }

  /// Random rollout biased towards the goal; returns its rewards plus the value of where it
  /// ends, −(cost-to-go of the risk map).
  double rollout(std::uint32_t cell) {
    double ret = 0.0;
    for (int k = 0; k < o_.rollout_depth; ++k) {
      if (cell == goal_idx_) return ret + o_.goal_reward;
      const std::uint32_t mask = grid_.neighbourhoodMask(cell);
      int legal[kDirectionCount];
      int count = 0, greedy = -1;
      double greedy_q = std::numeric_limits<double>::infinity();
      for (std::size_t d = 0; d < dirs_.size(); ++d) {
        if ((mask & footprint_[d]) != 0) continue;
        legal[count++] = static_cast<int>(d);
        const auto to = static_cast<std::size_t>(static_cast<std::ptrdiff_t>(cell) + off_[d]);
        const double q = risk_.enterCost(to, dirs_[d].cost) + cost_to_go_[to];
        if (q < greedy_q) {
          greedy_q = q;
          greedy = static_cast<int>(d);
        }
      }
      if (count == 0) break;
      const int d = rng_.uniform01() < o_.rollout_greedy
                        ? greedy
                        : legal[std::min(count - 1, static_cast<int>(rng_.uniform01() * count))];
      cell = static_cast<std::uint32_t>(static_cast<std::ptrdiff_t>(cell) +
                                        off_[static_cast<std::size_t>(d)]);
      ret -= risk_.enterCost(cell, dirs_[static_cast<std::size_t>(d)].cost);
    }
    if (cell == goal_idx_) return ret + o_.goal_reward;
    return ret - cost_to_go_[cell];
  }

  const OccupancyGrid& grid_;
  const RiskMap& risk_;
  const MctsOptions& o_;
  SeededRng rng_;
  const std::array<Direction, kDirectionCount>& dirs_;
  const std::array<std::uint32_t, kDirectionCount>& footprint_;
  std::array<std::ptrdiff_t, kDirectionCount> off_{};
  std::uint32_t goal_idx_;
  std::vector<std::uint8_t> on_path_;
  std::vector<double> cost_to_go_;
  std::vector<TreeNode> tree_;
  std::vector<int> path_;
};

}  // namespace

void MctsOptions::validate() const {
  if (iterations_per_step < 1)
    detail::badOption("MctsOptions", "iterations_per_step", iterations_per_step, ">= 1");
  if (rollout_depth < 0) detail::badOption("MctsOptions", "rollout_depth", rollout_depth, ">= 0");
  if (!(exploration >= 0.0)) detail::badOption("MctsOptions", "exploration", exploration, ">= 0");
  if (!(goal_reward >= 0.0)) detail::badOption("MctsOptions", "goal_reward", goal_reward, ">= 0");
  if (!(rollout_greedy >= 0.0 && rollout_greedy <= 1.0))
    detail::badOption("MctsOptions", "rollout_greedy", rollout_greedy, "in [0, 1]");
  if (max_steps < 1) detail::badOption("MctsOptions", "max_steps", max_steps, ">= 1");
}

SearchResult mctsPlan(const OccupancyGrid& grid, const RiskMap& risk, const Voxel& start,
                      const Voxel& goal, const MctsOptions& options) {
  options.validate();
  SearchResult result;
  result.status = detail::checkEndpoints(grid, start, goal);
  if (result.status != PlanStatus::kOk) return result;
  detail::checkAddressable(grid);
  Mcts mcts(grid, risk, goal, options);
  auto cur = static_cast<std::uint32_t>(grid.index(start));
  if (!mcts.reachable(cur)) {
    result.status = PlanStatus::kNoPath;
    return result;
  }
  const auto target = static_cast<std::uint32_t>(grid.index(goal));
  std::vector<Voxel> path{start};
  mcts.markExecuted(cur);
  for (int step = 0; step < options.max_steps && cur != target; ++step) {
    const std::uint32_t next = mcts.bestMove(cur, &result.expansions);
    if (next == cur) break;
    cur = next;
    mcts.markExecuted(cur);
    path.push_back(grid.voxelOf(cur));
  }
  if (cur == target) {
    result.status = PlanStatus::kOk;
    result.path = std::move(path);
    result.cost = pathCost(grid, result.path);
    return result;
  }
  result.status = PlanStatus::kNoPath;
  return result;
}

}  // namespace swarm::grid
