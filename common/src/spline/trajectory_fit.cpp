#include "swarm/spline/trajectory_fit.h"

#include <Eigen/Sparse>
#include <Eigen/SparseLU>
#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace swarm::spline {
namespace {

constexpr int kDegree = 3;
/// Where the pseudo knot sits inside the first and last interval (fraction of the interval).
constexpr double kPseudoKnotFraction = 1.0 / 3.0;
/// Local stretching stops once no hull bound exceeds its limit by more than this factor.
constexpr double kGoodEnoughRatio = 1.05;

std::size_t spanOf(const std::vector<double>& U, std::size_t n_ctrl, double t) {
  if (t >= U[n_ctrl]) {
    std::size_t s = n_ctrl - 1;
    while (s > kDegree && U[s] >= U[n_ctrl]) --s;
    return s;
  }
  const auto it = std::upper_bound(U.begin() + kDegree, U.begin() + n_ctrl, t);
  return static_cast<std::size_t>(it - U.begin()) - 1;
}

std::vector<double> knotVector(const std::vector<double>& times) {
  const std::size_t n = times.size() - 1;
  std::vector<double> U(kDegree + 1, times.front());
  U.push_back(times[0] + kPseudoKnotFraction * (times[1] - times[0]));
  for (std::size_t i = 1; i < n; ++i) U.push_back(times[i]);
  U.push_back(times[n] - kPseudoKnotFraction * (times[n] - times[n - 1]));
  U.insert(U.end(), kDegree + 1, times.back());
  return U;
}

/// Largest violation ratio of the hull bounds touching each waypoint interval.
std::vector<double> intervalViolations(const BSpline& s, const std::vector<double>& times,
                                       const FitOptions& o, double& worst) {
  const BSpline vel = s.derivativeCurve();
  const BSpline acc = vel.derivativeCurve();
  std::vector<double> ratio(times.size() - 1, 0.0);
  worst = 0.0;
  auto spread = [&](const BSpline& d, double limit, bool square_root) {
    const auto& U = d.knots();
    const int p = d.degree();
    for (std::size_t j = 0; j < d.controlPoints().size(); ++j) {
      double r = d.controlPoints()[j].norm() / limit;
      if (square_root) r = std::sqrt(r);
      worst = std::max(worst, r);
      const double lo = U[j], hi = U[j + p + 1];
      for (std::size_t i = 0; i + 1 < times.size(); ++i) {
        if (times[i] < hi && times[i + 1] > lo) ratio[i] = std::max(ratio[i], r);
      }
    }
  };
  spread(vel, o.v_max_mps, false);
  spread(acc, o.a_max_mps2, true);
  return ratio;
}

/// Solves the interpolation system; keeps the sparse LU's symbolic analysis across calls with
/// the same number of waypoints (the timing iterations only change values, not the pattern).
class InterpolationSolver {
 public:
  BSpline solve(const std::vector<Vec3>& Q, const std::vector<double>& times, const EndState& start,
                const EndState& end) {
    if (Q.size() < 2 || Q.size() != times.size()) {
      throw std::invalid_argument("interpolateWaypoints: need >= 2 waypoints with one time each");
    }
    for (std::size_t i = 0; i + 1 < times.size(); ++i) {
      if (!(times[i + 1] > times[i])) {
        throw std::invalid_argument("interpolateWaypoints: times must be strictly increasing");
      }
    }
    const std::vector<double> U = knotVector(times);
    const std::size_t m = U.size() - kDegree - 1;  // control points, = waypoints + 4
    Eigen::SparseMatrix<double> A(static_cast<Eigen::Index>(m), static_cast<Eigen::Index>(m));
    Eigen::MatrixXd rhs(static_cast<Eigen::Index>(m), 3);
    std::vector<Eigen::Triplet<double>> entries;
    Eigen::Index row = 0;
    // Every basis function of the span enters the pattern (even a zero value), so the pattern
    // depends only on the number of waypoints.
    auto addRow = [&](double t, int deriv, const Vec3& value) {
      const std::size_t span = spanOf(U, m, t);
      const auto ders = basisFunctionDerivatives(U, kDegree, span, t, deriv);
      for (int j = 0; j <= kDegree; ++j) {
        entries.emplace_back(row, static_cast<Eigen::Index>(span - kDegree + j), ders[deriv][j]);
      }
      rhs.row(row) = value.transpose();
      ++row;
    };
    addRow(times.front(), 0, Q.front());
    addRow(times.front(), 1, start.velocity_mps);
    addRow(times.front(), 2, start.acceleration_mps2);
    for (std::size_t i = 1; i + 1 < Q.size(); ++i) addRow(times[i], 0, Q[i]);
    addRow(times.back(), 2, end.acceleration_mps2);
    addRow(times.back(), 1, end.velocity_mps);
    addRow(times.back(), 0, Q.back());
    A.setFromTriplets(entries.begin(), entries.end());
    if (analysed_size_ != m) {
      lu_.analyzePattern(A);
      analysed_size_ = m;
    }
    lu_.factorize(A);
    if (lu_.info() != Eigen::Success) {
      throw std::runtime_error("interpolateWaypoints: singular interpolation system");
    }
    const Eigen::MatrixXd X = lu_.solve(rhs);
    std::vector<Vec3> ctrl(m);
    for (std::size_t i = 0; i < m; ++i) ctrl[i] = X.row(static_cast<Eigen::Index>(i)).transpose();
    return BSpline(kDegree, std::move(ctrl), U);
  }

 private:
  Eigen::SparseLU<Eigen::SparseMatrix<double>> lu_;
  std::size_t analysed_size_ = 0;
};

}  // namespace

BSpline interpolateWaypoints(const std::vector<Vec3>& Q, const std::vector<double>& times,
                             const EndState& start, const EndState& end) {
  InterpolationSolver solver;
  return solver.solve(Q, times, start, end);
}

namespace {

/// Finite and strictly increasing: what the interpolation system needs of the waypoint times.
bool increasing(const std::vector<double>& t) {
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (!std::isfinite(t[i]) || (i > 0 && !(t[i] > t[i - 1]))) return false;
  }
  return true;
}

}  // namespace

std::optional<BSpline> fitTimedSpline(const std::vector<Vec3>& waypoints, const FitOptions& o,
                                      double t0, const EndState& start, const EndState& end) {
  if (waypoints.size() < 2) return std::nullopt;
  return fitTimedSplineWithDurations(waypoints, std::vector<double>(waypoints.size() - 1, 0.0), o,
                                     t0, start, end);
}

std::optional<BSpline> fitTimedSplineWithDurations(const std::vector<Vec3>& waypoints,
                                                   std::vector<double> h, const FitOptions& o,
                                                   double t0, const EndState& start,
                                                   const EndState& end) {
  if (waypoints.size() < 2 || h.size() + 1 != waypoints.size()) return std::nullopt;
  for (std::size_t i = 0; i < h.size(); ++i) {
    const double len = (waypoints[i + 1] - waypoints[i]).norm();
    if (!(len > 1e-9) || !std::isfinite(h[i])) return std::nullopt;
    h[i] = std::max(h[i], len / o.v_max_mps);
  }
  auto timesOf = [&](const std::vector<double>& hs) {
    std::vector<double> t(hs.size() + 1, t0);
    for (std::size_t i = 0; i < hs.size(); ++i) t[i + 1] = t[i] + hs[i];
    return t;
  };
  std::vector<double> times = timesOf(h);
  if (!increasing(times)) return std::nullopt;
  InterpolationSolver solver;
  BSpline s = solver.solve(waypoints, times, start, end);
  double worst = 0.0;
  for (int it = 0; it < o.max_timing_iterations; ++it) {
    const std::vector<double> ratio = intervalViolations(s, times, o, worst);
    if (worst <= kGoodEnoughRatio) break;  // the final uniform scale removes the rest
    for (std::size_t i = 0; i < h.size(); ++i) {
      if (ratio[i] > 1.0) h[i] *= 1.0 + 0.5 * (ratio[i] - 1.0);
    }
    if (!increasing(timesOf(h))) return std::nullopt;
    times = timesOf(h);
    s = solver.solve(waypoints, times, start, end);
  }
  intervalViolations(s, times, o, worst);
  if (!std::isfinite(worst)) return std::nullopt;
  const bool at_rest = start.velocity_mps.isZero(0.0) && start.acceleration_mps2.isZero(0.0);
  if (at_rest) {
    if (worst > 1.0) s = s.scaledInTime(t0, worst * (1.0 + 1e-9));
    return s;
  }
  for (int it = 0; worst > 1.0; ++it) {
    if (it == o.max_timing_iterations) return std::nullopt;
    for (double& hi : h) hi *= std::sqrt(worst) * (1.0 + 1e-6);
    if (!increasing(timesOf(h))) return std::nullopt;
    times = timesOf(h);
    s = solver.solve(waypoints, times, start, end);
    intervalViolations(s, times, o, worst);
  }
  return s;
}

}  // namespace swarm::spline
