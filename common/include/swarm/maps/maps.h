#pragma once
/// Readers of the maps people fly in (OctoMap trees, PCD/PLY/text point clouds, MovingAI voxel
/// maps) and their conversion to obstacle points the clearance map understands.
///
/// Every reader takes the file's bytes (so the fuzzers drive them without files) and a name for
/// its messages; readMapFile() loads those bytes with a size limit. Bad content raises MapError
/// naming the file and what is wrong.

#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "swarm/core/types.h"

namespace swarm::maps {

/// A map file is missing, unreadable or malformed; the message names the file and the problem.
class MapError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// What space the map never observed counts as.
enum class UnknownSpace { kOccupied, kFree };

/// A dense grid of free or blocked cells at a map's finest resolution, over one region (the
/// planning bounds). Blocked means occupied, or unknown when unknown space counts as occupied.
class CellGrid {
 public:
  /// Cells of side cell_m whose faces lie on lattice_origin_m + k·cell_m, covering `region`,
  /// all set to `blocked`. Throws MapError (naming `name`) above max_cells cells.
  CellGrid(const Bounds& region, double cell_m, const Vec3& lattice_origin_m, bool blocked,
           const std::string& name, std::size_t max_cells = kMaxCells);

  /// Sets every cell whose centre lies in the box [lo_m, hi_m] (clipped to the grid).
  void fill(const Vec3& lo_m, const Vec3& hi_m, bool blocked);
  /// Frees every cell whose centre lies outside `keep` (a crop keeps only the map inside it).
  void freeOutside(const Bounds& keep);
  /// True when p lies in a blocked cell; points outside the grid are not map content (false).
  bool blockedAt(const Vec3& p) const;

  /// Obstacle points for the clearance map: the centre of every blocked cell that touches a free
  /// cell (26-neighbourhood), so every point of the blocked space's surface lies within
  /// cell_m·√3/2 of one, plus blocked cell centres on a lattice of stride
  /// interiorStride(reach_m), so every point of blocked space lies closer than reach_m to one.
  std::vector<Vec3> obstaclePoints(double reach_m) const;
  /// Largest lattice stride (cells, at least 1) that keeps blocked space closer than reach_m to
  /// an obstacle point: stride·cell_m·√3 < reach_m.
  int interiorStride(double reach_m) const;

  double cellSize() const { return cell_m_; }
  const std::array<int, 3>& dims() const { return dims_; }
  /// Number of blocked cells.
  std::size_t blockedCount() const;

  /// Largest grid accepted (cells, one byte each): more is not one flight's map.
  static constexpr std::size_t kMaxCells = std::size_t{1} << 28;

 private:
  std::size_t index(int i, int j, int k) const {
    return static_cast<std::size_t>(i) +
           static_cast<std::size_t>(dims_[0]) *
               (static_cast<std::size_t>(j) + static_cast<std::size_t>(dims_[1]) * k);
  }
  Vec3 centre(int i, int j, int k) const;
  /// 1 where a cell and its whole 26-neighbourhood are blocked (cells outside the grid count as
  /// blocked: outside lies outside the planning bounds, never free space to fly in).
  std::vector<std::uint8_t> interiorCells() const;

  double cell_m_;
  Vec3 origin_m_;  ///< lower corner of cell (0, 0, 0)
  std::array<int, 3> dims_{};
  std::vector<std::uint8_t> blocked_;
};

/// OctoMap reading options (`octomap:` in a scenario).
struct OctomapOptions {
  double occupancy_threshold = 0.5;  ///< a leaf at least this likely occupied is an obstacle
  UnknownSpace unknown = UnknownSpace::kOccupied;  ///< unmapped space is not safe to fly into
  /// Largest grid over the region at the tree's resolution (a fine tree over large bounds is an
  /// error naming the fix, not minutes of work).
  std::size_t max_cells = CellGrid::kMaxCells;
};

/// Largest map file accepted by readMapFile: larger is not a scan of one scenario.
constexpr std::uintmax_t kMaxMapFileBytes = std::uintmax_t{256} << 20;

/// The bytes of a map file; MapError when it is missing, not a regular file, unreadable or
/// larger than kMaxMapFileBytes.
std::string readMapFile(const std::string& path);

/// An OctoMap tree (binary `.bt` or full `.ot`, OcTree only) as cells over `region`: occupied
/// leaves of every depth at their true extent, free leaves free, unknown space as options say.
/// The tree's structure is checked before OctoMap reads it (truncation, depth > 16, bad sizes).
/// An occupancy_threshold above every leaf's occupancy (or at or below every leaf's, counting
/// OctoMap's clamping limits, 0.971 and 0.1192 for a `.bt`) is a MapError: it would free every
/// scanned obstacle (or fill every scanned free leaf).
CellGrid parseOctomap(const std::string& bytes, const std::string& name, const Bounds& region,
                      const OctomapOptions& options);

/// A MovingAI `.3dmap` (first line "voxel X Y Z", then one blocked voxel "x y z" a line) as
/// cells over `region`: voxel (x, y, z) spans origin_m + [x, x+1]·voxel_size_m on each axis and
/// is split into cells_per_voxel³ cells (finer cells keep the obstacle points close to the
/// voxels' faces). Space inside the region but outside the map's extent is blocked, as the
/// format says.
CellGrid parseVoxelMap(const std::string& bytes, const std::string& name, const Bounds& region,
                       double voxel_size_m, const Vec3& origin_m, int cells_per_voxel);

/// Point-cloud formats readPointCloud understands.
enum class CloudFormat { kText, kPcd, kPly };

/// The format a cloud file's name says: `.pcd`, `.ply`, anything else `x y z` text lines.
CloudFormat cloudFormatOf(const std::string& name);

/// The points of a cloud: PCD (ascii or binary; fields x, y, z of type F), PLY (ascii,
/// binary_little_endian or binary_big_endian; vertex properties x, y, z), or `x y z` text
/// lines (`#` comments). NaN or infinite points are errors.
std::vector<Vec3> parsePointCloud(const std::string& bytes, const std::string& name,
                                  CloudFormat format);

}  // namespace swarm::maps
