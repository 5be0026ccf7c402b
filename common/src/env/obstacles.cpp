#include "swarm/env/obstacles.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "swarm/core/constants.h"

namespace swarm::env {
namespace {

double boxDistance(const Box& b, const Vec3& p) {
  const Vec3 c = (b.min_m + b.max_m) / 2.0;
  const Vec3 h = (b.max_m - b.min_m) / 2.0;
  const Vec3 q = (p - c).cwiseAbs() - h;
  return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
}

double cylinderDistance(const Cylinder& c, const Vec3& p) {
  const double r = std::hypot(p.x() - c.base_center_m.x(), p.y() - c.base_center_m.y());
  const double half_h = c.height_m / 2.0;
  const double dz = std::abs(p.z() - (c.base_center_m.z() + half_h)) - half_h;
  const double dr = r - c.radius_m;
  return std::hypot(std::max(dr, 0.0), std::max(dz, 0.0)) + std::min(std::max(dr, dz), 0.0);
}

/// Number of grid steps covering length with spacing at most `spacing`.
int steps(double length, double spacing) {
  return std::max(1, static_cast<int>(std::ceil(length / spacing)));
}

void sampleRect(const Vec3& origin, const Vec3& u, const Vec3& v, double spacing,
                std::vector<Vec3>& out) {
  const int nu = steps(u.norm(), spacing);
  const int nv = steps(v.norm(), spacing);
  for (int i = 0; i <= nu; ++i) {
    for (int j = 0; j <= nv; ++j) {
      out.push_back(origin + u * (static_cast<double>(i) / nu) + v * (static_cast<double>(j) / nv));
    }
  }
}

void sampleDisc(const Vec3& center, double radius, double spacing, std::vector<Vec3>& out) {
  const int rings = steps(radius, spacing);
  out.push_back(center);
  for (int i = 1; i <= rings; ++i) {
    const double r = radius * i / rings;
    const int n = steps(2.0 * kPi * r, spacing);
    for (int k = 0; k < n; ++k) {
      const double a = 2.0 * kPi * k / n;
      out.push_back(center + Vec3(r * std::cos(a), r * std::sin(a), 0.0));
    }
  }
}

}  // namespace

double signedDistance(const Shape& shape, const Vec3& p) {
  struct Visitor {
    const Vec3& p;
    double operator()(const Box& b) const { return boxDistance(b, p); }
    double operator()(const Sphere& s) const { return (p - s.center_m).norm() - s.radius_m; }
    double operator()(const Cylinder& c) const { return cylinderDistance(c, p); }
    double operator()(const PointCloud& c) const {
      double best = std::numeric_limits<double>::infinity();
      for (const Vec3& q : c.points_m) best = std::min(best, (p - q).squaredNorm());
      return std::sqrt(best);
    }
  };
  return std::visit(Visitor{p}, shape);
}

std::vector<Vec3> surfacePoints(const Shape& shape, double spacing_m) {
  std::vector<Vec3> out;
  struct Visitor {
    double h;
    std::vector<Vec3>& out;
    void operator()(const Box& b) const {
      const Vec3 d = b.max_m - b.min_m;
      const Vec3 ex(d.x(), 0, 0), ey(0, d.y(), 0), ez(0, 0, d.z());
      sampleRect(b.min_m, ex, ey, h, out);
      sampleRect(b.min_m + ez, ex, ey, h, out);
      sampleRect(b.min_m, ex, ez, h, out);
      sampleRect(b.min_m + ey, ex, ez, h, out);
      sampleRect(b.min_m, ey, ez, h, out);
      sampleRect(b.min_m + ex, ey, ez, h, out);
    }
    void operator()(const Sphere& s) const {
      const int rings = steps(kPi * s.radius_m, h);
      for (int i = 0; i <= rings; ++i) {
        const double polar = kPi * i / rings;
        const double r = s.radius_m * std::sin(polar);
        const int n = std::max(1, steps(2.0 * kPi * r, h));
        for (int k = 0; k < n; ++k) {
          const double a = 2.0 * kPi * k / n;
          out.push_back(s.center_m +
                        Vec3(r * std::cos(a), r * std::sin(a), s.radius_m * std::cos(polar)));
        }
      }
    }
    void operator()(const Cylinder& c) const {
      sampleDisc(c.base_center_m, c.radius_m, h, out);
      sampleDisc(c.base_center_m + Vec3(0, 0, c.height_m), c.radius_m, h, out);
      const int n = steps(2.0 * kPi * c.radius_m, h);
      const int nz = steps(c.height_m, h);
      for (int k = 0; k < n; ++k) {
        const double a = 2.0 * kPi * k / n;
        for (int j = 0; j <= nz; ++j) {
          out.push_back(c.base_center_m + Vec3(c.radius_m * std::cos(a), c.radius_m * std::sin(a),
                                               c.height_m * j / nz));
        }
      }
    }
    void operator()(const PointCloud& c) const {
      out.insert(out.end(), c.points_m.begin(), c.points_m.end());
    }
  };
  std::visit(Visitor{spacing_m, out}, shape);
  return out;
}

}  // namespace swarm::env
