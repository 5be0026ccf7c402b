#pragma once
/// Optimal and weighted best-first search on the occupancy grid: Dijkstra, A* and 3D JPS.

#include <cstddef>
#include <string>
#include <vector>

#include "swarm/core/plan_status.h"
#include "swarm/grid/occupancy_grid.h"

namespace swarm::grid {

/// Priority f(n) of a best-first search from g (cost so far) and h (octile distance to goal).
/// Linear: f = g_weight·g + h_weight·h (Dijkstra: h_weight = 0; A*: 1, 1).
/// Adaptive (dynamic-JPS paper, adaptive weights): f = a(n)·g + b(n)·h with
/// a(n) = a0^(1−h/D), b(n) = b0^(h/D), where D is the Euclidean start–target distance (as the
/// paper defines it) and h/D is clamped to [0, 1] (the octile h can exceed D); far from the
/// goal the search is greedy (b → b0), near it the accumulated cost dominates (a → a0). The
/// paper's prose says a(n) "decreases toward 1" near the target; its formula, used here, gives
/// a0 at h = 0.
struct Priority {
  /// Linear weights or the dynamic-JPS adaptive weights.
  enum class Kind { kLinear, kAdaptive };
  Kind kind = Kind::kLinear;
  double g_weight = 1.0;  ///< linear weight of g
  double h_weight = 1.0;  ///< linear weight of h
  double a0 = 1.5;        ///< adaptive weight base of g
  double b0 = 2.0;        ///< adaptive weight base of h
  double horizon = 1.0;   ///< D, voxels; set by the search (Euclidean start–goal) when adaptive
  /// Throws std::invalid_argument naming the bad field.
  void validate() const;
  /// f for this node.
  double operator()(double g, double h) const;
  /// True for linear weights with h_weight ≤ g_weight (A*, Dijkstra): the searches then keep
  /// optimality. Otherwise they never reopen an expanded node (weighted-A* practice), which
  /// bounds the work of the inadmissible adaptive priority.
  bool admissible() const { return kind == Kind::kLinear && h_weight <= g_weight && g_weight > 0; }
};

/// A* (optimal with the default weights).
inline Priority astarPriority() { return Priority{}; }
/// Dijkstra: uniform-cost search, h ignored.
inline Priority dijkstraPriority() {
  Priority p;
  p.h_weight = 0.0;
  return p;
}

/// Outcome of a grid search.
struct SearchResult {
  PlanStatus status = PlanStatus::kNoPath;
  /// Start to goal. A*/Dijkstra: every voxel; JPS: the jump points (consecutive ones lie on
  /// one of the 26 lines). Empty unless status is kOk.
  std::vector<Voxel> path;
  double cost = 0.0;           ///< path cost in voxel units (moves of 1, √2, √3)
  std::size_t expansions = 0;  ///< nodes taken from the open list and expanded
  /// JPS with a successor filter (TDC-JPS's cone): the filtered search ran dry and the
  /// successors the filter had dropped were searched too.
  bool used_deferred = false;
};

/// A* / Dijkstra / weighted A* with 26 neighbours and no corner cutting.
/// kStartInCollision / kGoalInCollision when the voxel is blocked or outside, kNoPath when
/// the goal is unreachable.
SearchResult astar(const OccupancyGrid& grid, const Voxel& start, const Voxel& goal,
                   const Priority& priority = astarPriority());

/// Options of 3D jump point search.
/// A jump stops after its bound and its end becomes a jump point: this bounds the cost of
/// scanning large empty volumes (a planar jump scans two axial sub-jumps per step, a volumetric
/// one three planar and three axial ones). Optimality is kept whatever the bounds: a bounded
/// end is expanded with the canonical successors, exactly where the jump would have continued.
struct JpsOptions {
  int max_jump_steps = 16;             ///< bound of axial jumps, moves
  int max_planar_jump_steps = 16;      ///< bound of planar-diagonal jumps, moves
  int max_volumetric_jump_steps = 16;  ///< bound of volumetric-diagonal jumps, moves
  /// Throws std::invalid_argument naming the bad field.
  void validate() const;
};

/// Jump point search (Harabor & Grastien, AAAI 2011) extended to 3D under the no-corner-cutting
/// rule. Canonical successors of a move d are d and its sub-moves (zeroing some of its axes);
/// a move e outside that set is forced when the cheaper or equal detour from the parent
/// (the octile path, or e then d) is blocked. Optimal with the A* priority.
SearchResult jps(const OccupancyGrid& grid, const Voxel& start, const Voxel& goal,
                 const JpsOptions& options = {}, const Priority& priority = astarPriority());

/// Every voxel of a path whose consecutive points lie on one of the 26 lines (JPS output).
std::vector<Voxel> expandPath(const std::vector<Voxel>& path);
/// Keeps the start, the goal and the voxels where the move direction changes.
std::vector<Voxel> turningPoints(const std::vector<Voxel>& path);
/// Cost of a path of unit moves or straight 26-line segments, or -1 when a move is illegal.
double pathCost(const OccupancyGrid& grid, const std::vector<Voxel>& path);

}  // namespace swarm::grid
