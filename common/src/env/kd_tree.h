#pragma once
/// The one nanoflann KD-tree over 3D points used by the clearance map and the roadmap (1.4 API:
/// uint32_t indices, squared L2 distances).

#include <nanoflann.hpp>
#include <vector>

#include "swarm/core/types.h"

namespace swarm::detail {

/// nanoflann dataset adaptor over a vector of points (the vector must outlive the tree).
struct PointsAdaptor {
  const std::vector<Vec3>& pts;
  std::size_t kdtree_get_point_count() const { return pts.size(); }
  double kdtree_get_pt(std::size_t i, std::size_t dim) const { return pts[i][dim]; }
  template <class Bbox>
  bool kdtree_get_bbox(Bbox&) const {
    return false;
  }
};

/// Static KD-tree over 3D points with leaves of up to 10 points.
using KdTree =
    nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, PointsAdaptor>,
                                        PointsAdaptor, 3, std::uint32_t>;

/// Leaf size that balances build and query time for these point counts.
constexpr std::size_t kKdLeafSize = 10;

/// Owns its points and the KD-tree over them. The index refers to the owned vector, so a
/// PointTree never moves: hold it by unique_ptr (then moving its owner is safe).
class PointTree {
 public:
  /// Builds the index over `points`.
  explicit PointTree(std::vector<Vec3> points)
      : points_(std::move(points)),
        adaptor_{points_},
        index_(3, adaptor_, nanoflann::KDTreeSingleIndexAdaptorParams(kKdLeafSize)) {
    index_.buildIndex();
  }
  PointTree(const PointTree&) = delete;
  PointTree& operator=(const PointTree&) = delete;

  /// The indexed points, in insertion order.
  const std::vector<Vec3>& points() const { return points_; }

  /// Up to k nearest points to p: writes their indices and squared distances (k slots each)
  /// and returns how many were found.
  std::size_t nearest(const Vec3& p, std::size_t k, std::uint32_t* indices, double* dist_sq) const {
    nanoflann::KNNResultSet<double, std::uint32_t> result(k);
    result.init(indices, dist_sq);
    index_.findNeighbors(result, p.data(), nanoflann::SearchParams());
    return result.size();
  }

 private:
  std::vector<Vec3> points_;
  PointsAdaptor adaptor_;
  KdTree index_;
};

}  // namespace swarm::detail
