#pragma once
/// Obstacle clearance queries over the obstacle points, stored in a nanoflann KD-tree.

#include <memory>
#include <vector>

#include "swarm/core/types.h"
#include "swarm/env/obstacles.h"

namespace swarm::env {

/// Answers "how far is the nearest obstacle" for points and segments.
/// Obstacles are modelled as points (as the thesis does); solid shapes are also kept so a
/// point inside one reports a negative clearance. Immutable after construction; every
/// const method is safe to call from several threads.
class ClearanceMap {
 public:
  /// Builds the KD-tree over the surface samples of `shapes` (spacing `point_spacing_m`).
  ClearanceMap(std::vector<Shape> shapes, double point_spacing_m);
  ~ClearanceMap();
  ClearanceMap(ClearanceMap&&) noexcept;
  ClearanceMap& operator=(ClearanceMap&&) noexcept;

  /// Distance from p to the nearest obstacle, minus the sampling margin; negative inside a solid.
  /// Returns +infinity when the map holds no obstacle.
  double clearance(const Vec3& p) const;

  /// True when clearance(p) ≥ d_safe_m.
  bool isFree(const Vec3& p, double d_safe_m) const { return clearance(p) >= d_safe_m; }

  /// True when every point of segment ab has clearance ≥ d_safe_m. Steps by the clearance
  /// itself (sphere tracing): the ball of radius clearance − d_safe around a free point is free,
  /// so no obstacle is stepped over. A point closer than d_safe_m + kSegmentTolerance counts as
  /// blocked, which bounds the number of steps.
  bool segmentFree(const Vec3& a, const Vec3& b, double d_safe_m) const;

  /// All obstacle points (surface samples and clouds), in KD-tree order of insertion.
  const std::vector<Vec3>& points() const;
  /// The solid shapes, for exact inside tests.
  const std::vector<Shape>& shapes() const { return shapes_; }
  /// Margin subtracted from KD-tree distances to cover the gaps between surface samples.
  double samplingMargin() const { return margin_m_; }

  /// Smallest step, metres, of the sphere-tracing segment check.
  static constexpr double kSegmentTolerance = 1e-3;

 private:
  struct Tree;
  /// Axis-aligned bounds of a solid shape, for a cheap reject before its inside test.
  struct SolidBox {
    Vec3 min_m, max_m;
    std::size_t shape;
  };
  std::vector<Shape> shapes_;
  std::vector<SolidBox> solids_;
  double margin_m_ = 0.0;
  std::unique_ptr<Tree> tree_;
};

}  // namespace swarm::env
