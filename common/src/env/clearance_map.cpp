#include "swarm/env/clearance_map.h"

#include "kd_tree.h"

#include <cmath>
#include <limits>
#include <optional>

namespace swarm::env {
namespace {

/// Bounds of a solid shape; nullopt for a point cloud (no interior).
std::optional<std::pair<Vec3, Vec3>> solidBounds(const Shape& s) {
  if (const auto* b = std::get_if<Box>(&s)) return std::make_pair(b->min_m, b->max_m);
  if (const auto* p = std::get_if<Sphere>(&s)) {
    const Vec3 r = Vec3::Constant(p->radius_m);
    return std::make_pair(Vec3(p->center_m - r), Vec3(p->center_m + r));
  }
  if (const auto* c = std::get_if<Cylinder>(&s)) {
    const Vec3 r(c->radius_m, c->radius_m, 0.0);
    return std::make_pair(Vec3(c->base_center_m - r),
                          Vec3(c->base_center_m + r + Vec3(0, 0, c->height_m)));
  }
  return std::nullopt;
}

}  // namespace

/// Owns the points its adaptor refers to and lives on the heap, so moving the map (a new
/// static obstacle replaces World's map) never leaves the index pointing at a moved-from vector.
struct ClearanceMap::Tree : detail::PointTree {
  using PointTree::PointTree;
};

ClearanceMap::ClearanceMap(std::vector<Shape> shapes, double point_spacing_m)
    : shapes_(std::move(shapes)), margin_m_(point_spacing_m * std::sqrt(2.0) / 2.0) {
  std::vector<Vec3> points;
  for (std::size_t i = 0; i < shapes_.size(); ++i) {
    std::vector<Vec3> pts = surfacePoints(shapes_[i], point_spacing_m);
    points.insert(points.end(), pts.begin(), pts.end());
    if (const auto b = solidBounds(shapes_[i])) solids_.push_back({b->first, b->second, i});
  }
  if (!points.empty()) tree_ = std::make_unique<Tree>(std::move(points));
}

const std::vector<Vec3>& ClearanceMap::points() const {
  static const std::vector<Vec3> kNone;
  return tree_ ? tree_->points() : kNone;
}

ClearanceMap::~ClearanceMap() = default;
ClearanceMap::ClearanceMap(ClearanceMap&&) noexcept = default;
ClearanceMap& ClearanceMap::operator=(ClearanceMap&&) noexcept = default;

double ClearanceMap::clearance(const Vec3& p) const {
  for (const SolidBox& b : solids_) {
    if ((p.array() < b.min_m.array()).any() || (p.array() > b.max_m.array()).any()) continue;
    const double d = signedDistance(shapes_[b.shape], p);
    if (d < 0.0) return d;
  }
  if (!tree_) return std::numeric_limits<double>::infinity();
  std::uint32_t idx = 0;
  double dist_sq = 0.0;
  tree_->nearest(p, 1, &idx, &dist_sq);
  return std::sqrt(dist_sq) - margin_m_;
}

bool ClearanceMap::segmentFree(const Vec3& a, const Vec3& b, double d_safe_m) const {
  const double length = (b - a).norm();
  const Vec3 dir = length > 0.0 ? Vec3((b - a) / length) : Vec3::Zero();
  double s = 0.0;
  while (true) {
    const double c = clearance(a + dir * std::min(s, length));
    if (c < d_safe_m + kSegmentTolerance) return false;
    if (s >= length) return true;
    s += c - d_safe_m;
  }
}

}  // namespace swarm::env
