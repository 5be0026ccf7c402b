#include "swarm/spline/trajectory_fit.h"

#include <Eigen/Sparse>
#include <Eigen/SparseLU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace swarm::spline {
namespace {

constexpr int kDegree = 3;
/// Where the pseudo knot sits inside the first and last interval (fraction of the interval).
constexpr double kPseudoKnotFraction = 1.0 / 3.0;
/// Profile corrections stop once no certified bound exceeds its limit by more than this factor
/// (the final uniform scale removes the rest).
constexpr double kSettledRatio = 1.002;
/// A splice's local stretching stops once no hull bound exceeds its limit by this factor.
constexpr double kStretchSettledRatio = 1.0;
/// The deceleration share of a_max a splice's asked durations may demand from its start speed.
constexpr double kSpliceBrakeShare = 0.5;
/// Initial corner speed: the turn is taken with this share of a_max over the shorter
/// neighbouring segment (the spline's curvature peaks at the waypoint); corrections refine it.
constexpr double kCornerAccelShare = 0.25;
/// Timing waypoints are not placed closer than this share of the segment to another point.
constexpr double kMinTimingSpacing = 1e-2;
/// The points that end a rest ramp at the path's ends keep this far (metres) from other points.
constexpr double kMinRestRampSpacingM = 0.05;
/// A cruise at least this many ramps long gets a second point after its rest ramp.
constexpr double kLongCruiseRamps = 30.0;
/// Bytes of the published trajectory: per control point (3 doubles) and per knot.
constexpr double kBytesPerControlPoint = 24.0;
constexpr double kBytesPerKnot = 8.0;
/// Bytes of one 50 Hz position sample, and the sampling rate the messages are compared with.
constexpr double kBytesPerSample = 24.0;
constexpr double kSampleRateHz = 50.0;

std::size_t spanOf(const std::vector<double>& U, std::size_t n_ctrl, double t) {
  if (t >= U[n_ctrl]) {
    std::size_t s = n_ctrl - 1;
    while (s > kDegree && U[s] >= U[n_ctrl]) --s;
    return s;
  }
  const auto it = std::upper_bound(U.begin() + kDegree, U.begin() + n_ctrl, t);
  return static_cast<std::size_t>(it - U.begin()) - 1;
}

/// Where the two pseudo knots sit, as fractions of the first and the last interval.
struct PseudoKnots {
  double first = kPseudoKnotFraction;
  double last = kPseudoKnotFraction;
};

std::vector<double> knotVector(const std::vector<double>& times, const PseudoKnots& pseudo) {
  const std::size_t n = times.size() - 1;
  std::vector<double> U(kDegree + 1, times.front());
  U.push_back(times[0] + pseudo.first * (times[1] - times[0]));
  for (std::size_t i = 1; i < n; ++i) U.push_back(times[i]);
  U.push_back(times[n] - pseudo.last * (times[n] - times[n - 1]));
  U.insert(U.end(), kDegree + 1, times.back());
  return U;
}

/// Solves the interpolation system; keeps the sparse LU's symbolic analysis across calls with
/// the same number of waypoints (the timing iterations only change values, not the pattern).
/// Empty when the system is singular (times so uneven that the end conditions cannot be met).
class InterpolationSolver {
 public:
  std::optional<BSpline> solve(const std::vector<Vec3>& Q, const std::vector<double>& times,
                               const EndState& start, const EndState& end,
                               const PseudoKnots& pseudo = {}) {
    if (Q.size() < 2 || Q.size() != times.size()) {
      throw std::invalid_argument("interpolateWaypoints: need >= 2 waypoints with one time each");
    }
    for (std::size_t i = 0; i + 1 < times.size(); ++i) {
      if (!(times[i + 1] > times[i])) {
        throw std::invalid_argument("interpolateWaypoints: times must be strictly increasing");
      }
    }
    const std::vector<double> U = knotVector(times, pseudo);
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
    if (lu_.info() != Eigen::Success) return std::nullopt;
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
  std::optional<BSpline> s = solver.solve(Q, times, start, end);
  if (!s) throw std::runtime_error("interpolateWaypoints: singular interpolation system");
  return std::move(*s);
}

namespace {

/// Finite and strictly increasing: what the interpolation system needs of the waypoint times.
bool increasing(const std::vector<double>& t) {
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (!std::isfinite(t[i]) || (i > 0 && !(t[i] > t[i - 1]))) return false;
  }
  return true;
}

/// A speed profile along the waypoint polyline: per node a speed cap, per segment a cruise cap
/// and the acceleration used to change speed. The node speeds follow from forward and backward
/// passes (accelerate as fast as allowed, brake in time for every cap); inside a segment the
/// speed is trapezoidal or triangular.
struct PathProfile {
  std::vector<double> length_m;        ///< per segment
  std::vector<double> node_cap_mps;    ///< per node; first and last are the fixed end speeds
  std::vector<double> cruise_cap_mps;  ///< per segment
  std::vector<double> accel_mps2;      ///< per segment
};

/// One segment's trapezoid: peak speed and the lengths of its acceleration and braking parts.
struct SegmentPhases {
  double peak_mps = 0.0;
  double accel_m = 0.0;
  double brake_m = 0.0;
  double duration_s = 0.0;
};

SegmentPhases phasesOf(double d, double va, double vb, double cap, double a) {
  SegmentPhases ph;
  ph.peak_mps = std::min(cap, std::sqrt(a * d + 0.5 * (va * va + vb * vb)));
  if (ph.peak_mps < std::max(va, vb) * (1.0 - 1e-12)) {
    // Speeds the profile cannot join at this acceleration (a fixed moving start): uniform change.
    ph.peak_mps = std::max(va, vb);
    ph.duration_s = 2.0 * d / std::max(va + vb, 1e-12);
    return ph;
  }
  ph.accel_m = (ph.peak_mps * ph.peak_mps - va * va) / (2.0 * a);
  ph.brake_m = (ph.peak_mps * ph.peak_mps - vb * vb) / (2.0 * a);
  const double cruise_m = std::max(0.0, d - ph.accel_m - ph.brake_m);
  ph.duration_s = (2.0 * ph.peak_mps - va - vb) / a + cruise_m / ph.peak_mps;
  return ph;
}

double turnAngle(const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 u = (b - a).normalized();
  const Vec3 w = (c - b).normalized();
  return std::acos(std::clamp(u.dot(w), -1.0, 1.0));
}

PathProfile initialProfile(const std::vector<Vec3>& w, const std::vector<double>& min_durations_s,
                           const FitOptions& o, double v_start, double v_end) {
  const std::size_t n = w.size() - 1;
  PathProfile p;
  p.length_m.resize(n);
  p.cruise_cap_mps.assign(n, o.v_max_mps);
  p.accel_mps2.assign(n, o.a_max_mps2);
  for (std::size_t i = 0; i < n; ++i) {
    p.length_m[i] = (w[i + 1] - w[i]).norm();
    if (min_durations_s[i] > 0.0) {
      p.cruise_cap_mps[i] = std::min(o.v_max_mps, p.length_m[i] / min_durations_s[i]);
    }
  }
  p.node_cap_mps.assign(n + 1, o.v_max_mps);
  p.node_cap_mps.front() = v_start;
  p.node_cap_mps.back() = v_end;
  for (std::size_t i = 1; i < n; ++i) {
    const double turn = turnAngle(w[i - 1], w[i], w[i + 1]);
    const double sine = std::sin(0.5 * turn);
    if (sine > 1e-6) {
      const double d = std::min(p.length_m[i - 1], p.length_m[i]);
      p.node_cap_mps[i] =
          std::min(o.v_max_mps, std::sqrt(kCornerAccelShare * o.a_max_mps2 * d / sine));
    }
  }
  return p;
}

/// Node speeds: the start speed is fixed; forward pass (reachable), backward pass (can brake).
std::vector<double> nodeSpeeds(const PathProfile& p) {
  const std::size_t n = p.length_m.size();
  std::vector<double> v(n + 1);
  v[0] = p.node_cap_mps[0];
  for (std::size_t i = 0; i < n; ++i) {
    const double reach = std::sqrt(v[i] * v[i] + 2.0 * p.accel_mps2[i] * p.length_m[i]);
    const double next_cruise = i + 1 < n ? p.cruise_cap_mps[i + 1] : p.cruise_cap_mps[i];
    v[i + 1] = std::min({p.node_cap_mps[i + 1], p.cruise_cap_mps[i], next_cruise, reach});
  }
  for (std::size_t i = n; i-- > 1;) {
    const double brake = std::sqrt(v[i + 1] * v[i + 1] + 2.0 * p.accel_mps2[i] * p.length_m[i]);
    v[i] = std::min(v[i], brake);
  }
  return v;
}

std::vector<SegmentPhases> profilePhases(const PathProfile& p, const std::vector<double>& v) {
  std::vector<SegmentPhases> out(p.length_m.size());
  for (std::size_t i = 0; i < out.size(); ++i) {
    out[i] = phasesOf(p.length_m[i], v[i], v[i + 1], p.cruise_cap_mps[i], p.accel_mps2[i]);
  }
  return out;
}

/// Index of the waypoint interval holding t (the last one for t at the end).
std::size_t intervalOf(const std::vector<double>& times, double t) {
  const auto it = std::upper_bound(times.begin(), times.end(), t);
  const long i = static_cast<long>(it - times.begin()) - 1;
  return static_cast<std::size_t>(std::clamp<long>(i, 0, static_cast<long>(times.size()) - 2));
}

/// Certified limit ratios of a fitted curve and, where they exceed 1, the profile lowered there.
/// Returns max(speed ratio, √(acceleration ratio)): the uniform time scale that would fix it.
double correctProfile(const BSpline& s, const std::vector<double>& times, const FitOptions& o,
                      const std::vector<double>& v_nodes, const std::vector<SegmentPhases>& phases,
                      PathProfile& p) {
  const std::size_t n = p.length_m.size();
  const BSpline vel = s.derivativeCurve();
  const BSpline acc = vel.derivativeCurve();
  double worst = 0.0;
  auto lowerNode = [&](std::size_t k, double factor) {
    if (k == 0 || k == n) return;  // the end speeds are given
    p.node_cap_mps[k] = std::min(p.node_cap_mps[k], v_nodes[k] * factor);
  };
  for (const BSpline::SpanBound& b : vel.spanNormBounds(o.bound_relative_tolerance)) {
    const double r = b.bound / o.v_max_mps;
    worst = std::max(worst, r);
    if (r <= kSettledRatio) continue;
    const std::size_t i = intervalOf(times, 0.5 * (b.t_begin_s + b.t_end_s));
    p.cruise_cap_mps[i] = std::min(p.cruise_cap_mps[i], phases[i].peak_mps / r);
    lowerNode(i, 1.0 / r);
    lowerNode(i + 1, 1.0 / r);
  }
  // A cubic's acceleration is piecewise linear: control point j is its value at knot j + 1.
  const std::vector<double>& U = acc.knots();
  for (std::size_t j = 0; j < acc.controlPoints().size(); ++j) {
    const Vec3& a = acc.controlPoints()[j];
    const double r = a.norm() / o.a_max_mps2;
    worst = std::max(worst, std::sqrt(r));
    if (r <= kSettledRatio) continue;
    const double t = U[j + 1];
    const Vec3 v = vel.eval(t);
    const double along = v.norm() > 1e-9 ? std::abs(a.dot(v.normalized())) : a.norm();
    const bool lateral = along * along < 0.5 * a.squaredNorm();
    const std::size_t i = intervalOf(times, t);
    const bool at_node = std::abs(times[i] - t) < 1e-12 && i > 0;
    if (lateral) {
      // Normal acceleration grows with the square of the speed; the turn spans the intervals
      // on both sides, so their far nodes slow down too.
      const std::size_t k = at_node ? i : i + 1;
      lowerNode(k, 1.0 / std::sqrt(r));
      lowerNode(k - 1, 1.0 / std::sqrt(r));
      if (k + 1 <= n) lowerNode(k + 1, 1.0 / std::sqrt(r));
    } else {
      p.accel_mps2[i] /= r;
      if (at_node) p.accel_mps2[i - 1] /= r;
    }
  }
  return worst;
}

std::vector<double> timesOf(double t0, const std::vector<double>& h) {
  std::vector<double> t(h.size() + 1, t0);
  for (std::size_t i = 0; i < h.size(); ++i) t[i + 1] = t[i] + h[i];
  return t;
}

/// Largest violation ratio of the plain hull bounds (control points) touching each waypoint
/// interval, and in `worst` the largest over the curve (√ for the acceleration: a time scale).
std::vector<double> hullViolations(const BSpline& s, const std::vector<double>& times,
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

/// The timing of a splice, whose start velocity is fixed in m/s: from the asked durations,
/// stretch each interval whose nearby control points exceed the limits, then scale all
/// durations and solve again until the plain hull bounds meet the limits.
std::optional<BSpline> stretchedSplice(const std::vector<Vec3>& waypoints, std::vector<double> h,
                                       const FitOptions& o, double t0, const EndState& start,
                                       const EndState& end) {
  // Durations that would slow the vehicle faster than kSpliceBrakeShare·a_max from its start
  // speed cannot be flown by a C² curve that starts at its present acceleration: shortened.
  const double v0 = start.velocity_mps.norm();
  double arc = 0.0;
  double floor_prev = v0;
  for (std::size_t i = 0; i < h.size(); ++i) {
    const double d = (waypoints[i + 1] - waypoints[i]).norm();
    arc += d;
    const double floor =
        std::sqrt(std::max(0.0, v0 * v0 - 2.0 * kSpliceBrakeShare * o.a_max_mps2 * arc));
    if (floor <= 0.0) break;
    h[i] = std::min(h[i], 2.0 * d / (floor_prev + floor));
    floor_prev = floor;
  }
  std::vector<double> times = timesOf(t0, h);
  if (!increasing(times)) return std::nullopt;
  InterpolationSolver solver;
  std::optional<BSpline> s = solver.solve(waypoints, times, start, end);
  if (!s) return std::nullopt;
  double worst = 0.0;
  for (int it = 0; it < o.max_timing_iterations; ++it) {
    const std::vector<double> ratio = hullViolations(*s, times, o, worst);
    if (worst <= kStretchSettledRatio) break;
    for (std::size_t i = 0; i < h.size(); ++i) {
      if (ratio[i] > 1.0) h[i] *= 1.0 + 0.5 * (ratio[i] - 1.0);
    }
    times = timesOf(t0, h);
    if (!increasing(times)) return std::nullopt;
    s = solver.solve(waypoints, times, start, end);
    if (!s) return std::nullopt;
  }
  hullViolations(*s, times, o, worst);
  for (int it = 0; worst > 1.0; ++it) {
    if (it == o.max_timing_iterations || !std::isfinite(worst)) return std::nullopt;
    for (double& hi : h) hi *= std::sqrt(worst) * (1.0 + 1e-6);
    times = timesOf(t0, h);
    if (!increasing(times)) return std::nullopt;
    s = solver.solve(waypoints, times, start, end);
    if (!s) return std::nullopt;
    const double before = worst;
    hullViolations(*s, times, o, worst);
    // The start velocity is fixed in m/s: when it points away from the route (a fast vehicle
    // turning sharply), slowing the rest down lengthens the overshoot and the bounds grow
    // without end. No slower timing can meet the limits then.
    if (!(worst < before)) return std::nullopt;
  }
  return s;
}

/// Share of the ideal acceleration time (v/a, or √(L/a) when shorter) a straight's jerk ramps
/// take. Each acceleration phase lasts one ramp longer than the trapezoid's, so a straight flies
/// within about 1 + kJerkRampShare / 2 of T*.
constexpr double kJerkRampShare = 0.1;

/// Rest-to-rest motion along a straight line with piecewise-linear acceleration (an S-curve):
/// the acceleration rises to a_max in τ, holds, falls to zero in τ, the vehicle cruises, and the
/// braking mirrors it. Each acceleration phase lasts v/a + τ and covers v·(v/a + τ)/2, so
/// L = v·(v/a + τ) + v·T_cruise. The cruise lasts at least τ: on a short line the cruise speed
/// is lowered to v = a·(√(τ² + L/a) − τ) instead (then the profile costs about as much as the
/// triangular one, 2√(L/a) + τ). A cubic B-spline with knots at the breakpoints holds it
/// exactly: its acceleration is piecewise linear.
class StraightProfile {
 public:
  StraightProfile(double length_m, double v_max_mps, double a_max_mps2) {
    const double a = a_max_mps2;
    tau_ = kJerkRampShare * std::min(v_max_mps / a, std::sqrt(length_m / a));
    const double v = std::min(v_max_mps, a * (std::sqrt(tau_ * tau_ + length_m / a) - tau_));
    const double ramp = v / a + tau_;
    const double cruise = length_m / v - ramp;
    const std::vector<std::pair<double, double>> accel{{0.0, 0.0},
                                                       {tau_, a},
                                                       {ramp - tau_, a},
                                                       {ramp, 0.0},
                                                       {ramp + cruise, 0.0},
                                                       {ramp + cruise + tau_, -a},
                                                       {2.0 * ramp + cruise - tau_, -a},
                                                       {2.0 * ramp + cruise, 0.0}};
    breaks_.push_back({0.0, 0.0, 0.0, 0.0});
    for (std::size_t k = 1; k < accel.size(); ++k) {
      const Break& b = breaks_.back();
      const double dt = accel[k].first - b.t;
      const double jerk = (accel[k].second - b.a) / dt;
      breaks_.push_back({accel[k].first, accel[k].second, b.v + b.a * dt + 0.5 * jerk * dt * dt,
                         b.x + b.v * dt + 0.5 * b.a * dt * dt + jerk * dt * dt * dt / 6.0});
    }
  }

  double duration() const { return breaks_.back().t; }
  double ramp() const { return tau_; }

  /// Arc length reached at time t.
  double arcAt(double t) const {
    t = std::clamp(t, 0.0, duration());
    std::size_t k = 0;
    while (k + 2 < breaks_.size() && breaks_[k + 1].t <= t) ++k;
    const Break& b = breaks_[k];
    const double dt = t - b.t;
    const double jerk = (breaks_[k + 1].a - b.a) / (breaks_[k + 1].t - b.t);
    return b.x + b.v * dt + 0.5 * b.a * dt * dt + jerk * dt * dt * dt / 6.0;
  }

  /// Time at which arc s is reached: the arc grows strictly inside (0, T), so bisection.
  double timeAt(double s) const {
    double lo = 0.0, hi = duration();
    for (int it = 0; it < 200 && hi - lo > 1e-13 * duration(); ++it) {
      const double mid = 0.5 * (lo + hi);
      (arcAt(mid) < s ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
  }

  /// The breakpoints between the first ramp's end and the last ramp's start: the times of the
  /// timing waypoints (the two ramp ends are the interpolation's pseudo knots).
  std::vector<double> innerBreakTimes() const {
    std::vector<double> t;
    for (std::size_t k = 2; k + 2 < breaks_.size(); ++k) t.push_back(breaks_[k].t);
    return t;
  }

 private:
  struct Break {
    double t, a, v, x;  ///< time, and the acceleration, speed and arc there
  };
  std::vector<Break> breaks_;
  double tau_ = 0.0;
};

/// Arc positions of waypoints that lie, in order, on the segment from the first to the last (a
/// straight path); empty otherwise.
std::vector<double> straightArcs(const std::vector<Vec3>& w) {
  if (w.size() < 2) return {};
  const double length = (w.back() - w.front()).norm();
  if (!(length > 1e-9)) return {};
  const Vec3 dir = (w.back() - w.front()) / length;
  const double tolerance = 1e-9 * std::max(1.0, length);
  std::vector<double> arcs;
  for (const Vec3& p : w) {
    const Vec3 d = p - w.front();
    const double s = d.dot(dir);
    if ((d - s * dir).norm() > tolerance) return {};
    if (!arcs.empty() && !(s > arcs.back() + tolerance)) return {};
    arcs.push_back(s);
  }
  arcs.back() = length;
  return arcs;
}

/// A straight path from rest to rest timed by its S-curve: waypoint times from the profile,
/// pseudo knots on the ramp ends, then certified like every fit and scaled to the limits (and to
/// the durations asked for). When the waypoints are the ones withTimingWaypoints placed, the
/// curve is the S-curve itself. nullopt for a path that is not straight.
std::optional<BSpline> straightSpline(const std::vector<Vec3>& waypoints,
                                      const std::vector<double>& requested, const FitOptions& o,
                                      double t0) {
  const std::vector<double> arcs = straightArcs(waypoints);
  if (arcs.empty()) return std::nullopt;
  const StraightProfile profile(arcs.back(), o.v_max_mps, o.a_max_mps2);
  std::vector<double> times{t0};
  for (std::size_t i = 1; i + 1 < arcs.size(); ++i) times.push_back(t0 + profile.timeAt(arcs[i]));
  times.push_back(t0 + profile.duration());
  if (!increasing(times)) return std::nullopt;
  const double tau = profile.ramp();
  const double first = times[1] - times[0];
  const double last = times.back() - times[times.size() - 2];
  PseudoKnots pseudo;
  if (tau < kPseudoKnotFraction * first) pseudo.first = tau / first;
  if (tau < kPseudoKnotFraction * last) pseudo.last = tau / last;
  InterpolationSolver solver;
  const std::optional<BSpline> s = solver.solve(waypoints, times, {}, {}, pseudo);
  if (!s) return std::nullopt;
  const LimitBounds b = limitBounds(*s, o.bound_relative_tolerance);
  double scale = std::max(b.speed_mps / o.v_max_mps, std::sqrt(b.accel_mps2 / o.a_max_mps2));
  if (!std::isfinite(scale) || !(scale > 0.0)) return std::nullopt;
  scale *= 1.0 + 1e-9;
  for (std::size_t i = 0; i < requested.size(); ++i) {
    scale = std::max(scale, requested[i] / (times[i + 1] - times[i]));
  }
  return s->scaledInTime(t0, scale);
}

}  // namespace

double restToRestTimeBound(double length_m, double v, double a) {
  if (!(v > 0.0) || !(a > 0.0) || length_m < 0.0) {
    throw std::invalid_argument("restToRestTimeBound: limits must be positive, length >= 0");
  }
  if (length_m >= v * v / a) return length_m / v + v / a;
  return 2.0 * std::sqrt(length_m / a);
}

LimitBounds limitBounds(const BSpline& curve, double relative_tolerance) {
  const BSpline vel = curve.derivativeCurve();
  LimitBounds b;
  b.speed_mps = vel.refinedHullNormBound(relative_tolerance);
  b.accel_mps2 = vel.derivativeCurve().refinedHullNormBound(relative_tolerance);
  return b;
}

std::vector<Vec3> withTimingWaypoints(const std::vector<Vec3>& w, const FitOptions& o) {
  if (w.size() < 2) return w;
  for (std::size_t i = 0; i + 1 < w.size(); ++i) {
    if (!((w[i + 1] - w[i]).norm() > 1e-9)) return w;
  }
  if (const std::vector<double> arcs = straightArcs(w); !arcs.empty()) {
    // A straight path's points sit on its S-curve's breakpoints, which the fit then reproduces.
    const StraightProfile profile(arcs.back(), o.v_max_mps, o.a_max_mps2);
    const Vec3 dir = (w.back() - w.front()) / arcs.back();
    std::vector<Vec3> out{w.front()};
    for (double t : profile.innerBreakTimes()) out.push_back(w.front() + profile.arcAt(t) * dir);
    out.push_back(w.back());
    return out;
  }
  const std::size_t n = w.size() - 1;
  const PathProfile p = initialProfile(w, std::vector<double>(n, 0.0), o, 0.0, 0.0);
  const std::vector<double> v = nodeSpeeds(p);
  const std::vector<SegmentPhases> ph = profilePhases(p, v);
  double duration_s = 0.0;
  for (const SegmentPhases& s : ph) duration_s += s.duration_s;
  // Waypoints m give m + 4 control points and m + 8 knots.
  const double budget_bytes =
      kSampleRateHz * duration_s * kBytesPerSample / o.min_message_compression;
  const double fixed_bytes = 4.0 * kBytesPerControlPoint + 8.0 * kBytesPerKnot;
  const long max_points = static_cast<long>(
      std::floor((budget_bytes - fixed_bytes) / (kBytesPerControlPoint + kBytesPerKnot)));
  long spare = std::max<long>(max_points - static_cast<long>(w.size()), o.free_timing_waypoints);
  // Candidate arc positions per segment: phase changes, and the middle of long phases.
  std::vector<std::vector<double>> extra(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double d = p.length_m[i];
    std::vector<double> at;
    // The ramp from rest at the path's start and to rest at its end ends on a point, however
    // short: a ramp of v²/2a = 0.18 m on a 30 m segment (v_max 0.6 m/s) that no point ends leaves
    // the segment one smooth bump at a third of the speed (da1_crop6 vehicle 6: 2.22 × T*).
    // Points there keep kMinRestRampSpacingM apart, not a share of the segment. Before a cruise
    // of kLongCruiseRamps ramps or more a second point lies one ramp on: the piece between the
    // two takes the curve from the ramp's acceleration to the cruise, which the long cruise
    // piece alone did with a bulge in speed that the limits then scaled down (80 m at 0.6 m/s:
    // 1.46 × T*, now 1.01). Elsewhere a short ramp (to or from a corner speed) is left out:
    // points that close to a corner stiffen the curve there.
    const double rest_spacing = std::min(kMinRestRampSpacingM, kMinTimingSpacing * d);
    auto add = [&](double s, bool rest_ramp = false) {
      const double spacing = rest_ramp ? rest_spacing : kMinTimingSpacing * d;
      if (rest_ramp) s = std::clamp(s, spacing, d - spacing);
      if (s < spacing || s > d - spacing) return;
      for (double q : at) {
        if (std::abs(q - s) < spacing) return;
      }
      at.push_back(s);
    };
    const double accel_end = ph[i].accel_m;
    const double brake_start = d - ph[i].brake_m;
    const double cruise_m = d - ph[i].accel_m - ph[i].brake_m;
    add(accel_end, i == 0);
    add(brake_start, i + 1 == n);
    if (i == 0 && cruise_m >= kLongCruiseRamps * accel_end) {
      add(2.0 * std::max(accel_end, rest_spacing), true);
    }
    if (i + 1 == n && cruise_m >= kLongCruiseRamps * ph[i].brake_m) {
      add(d - 2.0 * std::max(ph[i].brake_m, rest_spacing), true);
    }
    add(0.5 * accel_end);
    add(0.5 * (brake_start + d));
    if (static_cast<int>(at.size()) > o.max_timing_waypoints_per_segment) {
      at.resize(static_cast<std::size_t>(std::max(0, o.max_timing_waypoints_per_segment)));
    }
    extra[i] = std::move(at);
  }
  // Longest segments first (most time to gain), phase changes before the middles of phases,
  // while the message budget lasts.
  std::vector<std::size_t> order(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return ph[a].duration_s > ph[b].duration_s;
  });
  for (std::size_t i : order) {
    const long take = std::clamp<long>(spare, 0, static_cast<long>(extra[i].size()));
    extra[i].resize(static_cast<std::size_t>(take));
    spare -= take;
  }
  std::vector<Vec3> out;
  for (std::size_t i = 0; i < n; ++i) {
    out.push_back(w[i]);
    std::sort(extra[i].begin(), extra[i].end());
    const Vec3 dir = (w[i + 1] - w[i]) / p.length_m[i];
    for (double s : extra[i]) out.push_back(w[i] + s * dir);
  }
  out.push_back(w.back());
  return out;
}

std::optional<BSpline> fitTimedSpline(const std::vector<Vec3>& waypoints, const FitOptions& o,
                                      double t0, const EndState& start, const EndState& end) {
  if (waypoints.size() < 2) return std::nullopt;
  return fitTimedSplineWithDurations(waypoints, std::vector<double>(waypoints.size() - 1, 0.0), o,
                                     t0, start, end);
}

std::optional<BSpline> fitTimedSplineWithDurations(const std::vector<Vec3>& waypoints,
                                                   std::vector<double> min_h, const FitOptions& o,
                                                   double t0, const EndState& start,
                                                   const EndState& end) {
  if (waypoints.size() < 2 || min_h.size() + 1 != waypoints.size()) return std::nullopt;
  const std::vector<double> requested = min_h;
  for (std::size_t i = 0; i < min_h.size(); ++i) {
    const double len = (waypoints[i + 1] - waypoints[i]).norm();
    if (!(len > 1e-9) || !std::isfinite(min_h[i])) return std::nullopt;
    min_h[i] = std::max(min_h[i], len / o.v_max_mps);
  }
  const bool at_rest = start.velocity_mps.isZero(0.0) && start.acceleration_mps2.isZero(0.0);
  if (!at_rest) return stretchedSplice(waypoints, min_h, o, t0, start, end);
  PathProfile profile =
      initialProfile(waypoints, min_h, o, start.velocity_mps.norm(), end.velocity_mps.norm());
  InterpolationSolver solver;
  std::vector<double> h(min_h.size());
  std::optional<BSpline> best;
  double best_duration = std::numeric_limits<double>::infinity();
  double best_worst = 0.0;
  double best_floor = 0.0;
  for (int it = 0; it <= o.max_timing_iterations; ++it) {
    const std::vector<double> v = nodeSpeeds(profile);
    const std::vector<SegmentPhases> phases = profilePhases(profile, v);
    for (std::size_t i = 0; i < h.size(); ++i) h[i] = std::max(phases[i].duration_s, min_h[i]);
    const std::vector<double> times = timesOf(t0, h);
    if (!increasing(times)) break;
    std::optional<BSpline> s = solver.solve(waypoints, times, start, end);
    if (!s) break;
    const double worst = correctProfile(*s, times, o, v, phases, profile);
    if (!std::isfinite(worst)) break;
    // Scaled uniformly by worst (faster when below the limits) this timing just meets them.
    // Never faster than the durations asked for: the scale stays at or above each ratio.
    double floor = 0.0;
    for (std::size_t i = 0; i < h.size(); ++i) floor = std::max(floor, requested[i] / h[i]);
    const double duration = (times.back() - t0) * std::max(worst, floor);
    if (duration < best_duration) {
      best_duration = duration;
      best = std::move(s);
      best_worst = worst;
      best_floor = floor;
    }
    if (worst <= kSettledRatio) break;
  }
  std::optional<BSpline> fitted;
  if (best && best_worst > 0.0) {
    fitted = best->scaledInTime(t0, std::max(best_worst * (1.0 + 1e-9), best_floor));
  }
  // A straight path flies its S-curve where that is faster: the profile above is trapezoidal,
  // with steps in acceleration that no C² curve follows, and its fit loses 10–20 % on short lines.
  if (end.velocity_mps.isZero(0.0) && end.acceleration_mps2.isZero(0.0)) {
    std::optional<BSpline> straight = straightSpline(waypoints, requested, o, t0);
    if (straight && (!fitted || straight->duration() < fitted->duration())) return straight;
  }
  return fitted;
}

}  // namespace swarm::spline
