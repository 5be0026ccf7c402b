#pragma once
/// The 26-connected move model of the MovingAI 3D benchmark (Brewer & Sturtevant, SoCS 2018).

#include <array>
#include <cmath>
#include <cstdint>

#include "swarm/grid/occupancy_grid.h"

namespace swarm::grid {

/// Number of moves: axial, planar-diagonal and volumetric-diagonal.
inline constexpr int kDirectionCount = 26;
/// √2, the cost of a planar-diagonal move.
inline constexpr double kSqrt2 = 1.41421356237309504880;
/// √3, the cost of a volumetric-diagonal move.
inline constexpr double kSqrt3 = 1.73205080756887729353;

/// One move: its step, how many axes it changes and its Euclidean length in voxels.
struct Direction {
  int dx = 0, dy = 0, dz = 0;
  int axes = 0;       ///< 1 axial, 2 planar diagonal, 3 volumetric diagonal
  double cost = 0.0;  ///< 1, √2 or √3
  /// Bit of the 27-bit neighbourhood mask that the target voxel occupies.
  std::uint32_t targetBit() const {
    return 1u << static_cast<unsigned>((dx + 1) + 3 * (dy + 1) + 9 * (dz + 1));
  }
};

/// The 26 moves in a fixed order (index 0..25).
const std::array<Direction, kDirectionCount>& directions();
/// Index of the move (dx, dy, dz), or -1 for (0, 0, 0) or steps outside {-1, 0, 1}.
int directionIndex(int dx, int dy, int dz);

/// Cells (27-bit neighbourhood mask relative to the source) that must be free for the move:
/// every voxel of the move's bounding box except the source (no corner or edge cutting,
/// the rule that reproduces the published MovingAI optima).
std::uint32_t moveFootprint(int dir);
/// All 26 footprints, indexed by direction (for hot loops).
const std::array<std::uint32_t, kDirectionCount>& moveFootprints();

/// True when the move is legal from a voxel whose neighbourhood mask is `blocked_mask`.
inline bool moveLegal(std::uint32_t blocked_mask, int dir) {
  return (blocked_mask & moveFootprint(dir)) == 0;
}
/// 26-bit mask (bit = direction index) of the legal moves for a neighbourhood mask.
std::uint32_t legalMoves(std::uint32_t blocked_mask);

/// 3D octile distance (dmax−dmid) + (dmid−dmin)·√2 + dmin·√3 of |dx|, |dy|, |dz|: the exact
/// free-space cost under this move model, hence an admissible and consistent heuristic.
double octileDistance(int dx, int dy, int dz);
/// Octile distance between two voxels.
inline double octileDistance(const Voxel& a, const Voxel& b) {
  return octileDistance(a.x - b.x, a.y - b.y, a.z - b.z);
}

/// Euclidean distance between two voxel centres, voxels.
inline double euclideanDistance(const Voxel& a, const Voxel& b) {
  const double dx = a.x - b.x, dy = a.y - b.y, dz = a.z - b.z;
  return std::sqrt(dx * dx + dy * dy + dz * dz);
}

}  // namespace swarm::grid
