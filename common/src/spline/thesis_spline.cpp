#include "swarm/spline/thesis_spline.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace swarm::spline {

namespace {

constexpr int kDegree = 3;

/// The point at distance d from `from` towards `to`.
Vec3 towards(const Vec3& from, const Vec3& to, double d) {
  return from + d * (to - from).normalized();
}

}  // namespace

std::vector<Vec3> thesisControlPolygon(const std::vector<Vec3>& w) {
  const std::size_t n = w.size();
  if (n < 2) throw std::invalid_argument("thesis spline: needs at least two waypoints");
  // 1-based as in the thesis: W(k), L(k) = |W(k+1) − W(k)|, e(k) its direction.
  std::vector<double> L(n + 1, 0.0);
  std::vector<Vec3> e(n + 1, Vec3::Zero());
  for (std::size_t k = 1; k < n; ++k) {
    const Vec3 s = w[k] - w[k - 1];
    L[k] = s.norm();
    if (!(L[k] > 1e-9)) {
      throw std::invalid_argument("thesis spline: waypoints " + std::to_string(k) + " and " +
                                  std::to_string(k + 1) + " coincide");
    }
    e[k] = s / L[k];
  }
  const auto W = [&](std::size_t k) -> const Vec3& { return w[k - 1]; };
  const auto d = [&](std::size_t k) { return std::min(L[k - 1], L[k]) / 3.0; };
  std::vector<Vec3> P;
  P.reserve(3 * n - 2);
  P.push_back(W(1));
  if (n == 2) {
    P.push_back(W(1) + L[1] / 3.0 * e[1]);
    P.push_back(W(2) - L[1] / 3.0 * e[1]);
    P.push_back(W(2));
    return P;
  }
  for (std::size_t k = 1; k < n; ++k) {
    Vec3 a, b;
    const bool even = k % 2 == 0;
    if (k == 1) {  // §3.2.1
      b = W(2) - d(2) * e[2];
      a = towards(W(1), b, d(2));
    } else if (k == n - 1 && even) {  // §3.2.4, even second-last waypoint
      a = W(k) + d(k) * e[k];
      b = W(n) - L[k] / 3.0 * e[k];
    } else if (k == n - 1) {  // §3.2.4, odd second-last waypoint
      a = W(k) + d(k) * e[k - 1];
      b = towards(W(n), a, d(k));
    } else if (even) {  // §3.2.2
      a = W(k) + d(k) * e[k];
      b = W(k + 1) - d(k + 1) * e[k];
    } else {  // §3.2.3
      a = W(k) + d(k) * e[k - 1];
      b = W(k + 1) - d(k + 1) * e[k + 1];
    }
    P.push_back(a);
    P.push_back(b);
    P.push_back(W(k + 1));
  }
  return P;
}

std::vector<double> clampedUniformKnots(std::size_t control_points, double t0_s,
                                        double duration_s) {
  if (control_points < kDegree + 1 || !(duration_s > 0.0)) {
    throw std::invalid_argument("clamped uniform knots: needs ≥ 4 control points and a duration");
  }
  const std::size_t spans = control_points - kDegree;
  std::vector<double> U(kDegree, t0_s);
  for (std::size_t j = 0; j <= spans; ++j) {
    U.push_back(j == spans
                    ? t0_s + duration_s
                    : t0_s + duration_s * static_cast<double>(j) / static_cast<double>(spans));
  }
  U.insert(U.end(), kDegree, t0_s + duration_s);
  return U;
}

BSpline thesisSpline(const std::vector<Vec3>& waypoints, double t0_s, double duration_s) {
  std::vector<Vec3> P = thesisControlPolygon(waypoints);
  std::vector<double> U = clampedUniformKnots(P.size(), t0_s, duration_s);
  return BSpline(kDegree, std::move(P), std::move(U));
}

std::vector<double> thesisWaypointTimes(const BSpline& s) {
  const std::vector<double>& U = s.knots();
  const std::size_t n = (s.controlPoints().size() + 2) / 3;
  std::vector<double> t{s.tBegin()};
  for (std::size_t k = 2; k < n; ++k) t.push_back(U[3 * k - 1]);
  t.push_back(s.tEnd());
  return t;
}

BSpline withoutKnotShift(const BSpline& curve) {
  const std::vector<double>& U = curve.knots();
  const std::size_t p = static_cast<std::size_t>(curve.degree());
  // Clamped: p + 1 equal knots at each end, and at least two interior steps to compare.
  if (U.size() < 2 * p + 4) return curve;
  for (std::size_t i = 1; i <= p; ++i) {
    if (U[i] != U[0] || U[U.size() - 1 - i] != U.back()) return curve;
  }
  const double h = U[p + 2] - U[p + 1];
  const double tol = 1e-9 * std::max(1.0, std::abs(U.back()));
  for (std::size_t i = p + 1; i + p + 1 < U.size(); ++i) {
    if (std::abs((U[i + 1] - U[i]) - h) > tol) return curve;
  }
  const double delta = (U[p + 1] - U[p]) - h;
  if (!(delta > tol)) return curve;
  std::vector<double> base = U;
  for (std::size_t i = p + 1; i < base.size(); ++i) base[i] -= delta;
  return BSpline(curve.degree(), curve.controlPoints(), std::move(base));
}

std::optional<BSpline> fitThesisSpline(const std::vector<Vec3>& waypoints,
                                       const FitOptions& options, double t0_s,
                                       std::optional<double> duration_s) {
  if (waypoints.size() < 2) return std::nullopt;
  for (std::size_t i = 1; i < waypoints.size(); ++i) {
    if (!((waypoints[i] - waypoints[i - 1]).norm() > 1e-9)) return std::nullopt;
  }
  const BSpline unit = thesisSpline(waypoints, t0_s, 1.0);
  const LimitBounds b = limitBounds(unit, options.bound_relative_tolerance);
  if (duration_s) {
    const double T = *duration_s;
    if (b.speed_mps / T > options.v_max_mps || b.accel_mps2 / (T * T) > options.a_max_mps2) {
      return std::nullopt;
    }
    return unit.scaledInTime(t0_s, T);
  }
  const double T =
      std::max(b.speed_mps / options.v_max_mps, std::sqrt(b.accel_mps2 / options.a_max_mps2));
  return unit.scaledInTime(t0_s, T * (1.0 + 1e-9));
}

}  // namespace swarm::spline
