#include "swarm/spline/bspline.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace swarm::spline {

BSpline BSpline::constant(const Vec3& p, double t0_s, double t1_s) {
  return BSpline(3, std::vector<Vec3>(4, p), {t0_s, t0_s, t0_s, t0_s, t1_s, t1_s, t1_s, t1_s});
}

std::string BSpline::validate(int degree, const std::vector<Vec3>& control_points,
                              const std::vector<double>& knots) {
  std::ostringstream why;
  if (degree < 0 || degree > 7) {
    why << "degree " << degree << " outside 0..7";
  } else if (control_points.size() < static_cast<std::size_t>(degree) + 1) {
    why << control_points.size() << " control points, need at least " << degree + 1;
  } else if (knots.size() != control_points.size() + static_cast<std::size_t>(degree) + 1) {
    why << knots.size() << " knots for " << control_points.size() << " control points of degree "
        << degree << ", need " << control_points.size() + degree + 1;
  } else if (!std::all_of(knots.begin(), knots.end(), [](double k) { return std::isfinite(k); })) {
    why << "non-finite knot";
  } else if (!std::is_sorted(knots.begin(), knots.end())) {
    why << "knots not non-decreasing";
  } else if (!(knots[knots.size() - 1 - degree] > knots[degree])) {
    why << "empty parameter domain";
  } else if (!std::all_of(control_points.begin(), control_points.end(),
                          [](const Vec3& p) { return p.allFinite(); })) {
    why << "non-finite control point";
  }
  return why.str();
}

BSpline::BSpline(int degree, std::vector<Vec3> control_points, std::vector<double> knots)
    : degree_(degree), control_points_(std::move(control_points)), knots_(std::move(knots)) {
  const std::string why = validate(degree_, control_points_, knots_);
  if (!why.empty()) throw std::invalid_argument("BSpline: " + why);
}

std::size_t BSpline::findSpan(double t) const {
  const std::size_t n = control_points_.size() - 1;
  if (t >= knots_[n + 1]) {
    std::size_t span = n;
    while (span > static_cast<std::size_t>(degree_) && knots_[span] >= knots_[n + 1]) --span;
    return span;
  }
  if (t <= knots_[degree_]) {
    std::size_t span = degree_;
    while (span + 1 <= n && knots_[span + 1] <= knots_[degree_]) ++span;
    return span;
  }
  const auto it = std::upper_bound(knots_.begin() + degree_, knots_.begin() + n + 1, t);
  return static_cast<std::size_t>(it - knots_.begin()) - 1;
}

Vec3 BSpline::eval(double t) const {
  t = std::clamp(t, tBegin(), tEnd());
  const std::size_t k = findSpan(t);
  const int p = degree_;
  Vec3 d[8];
  for (int j = 0; j <= p; ++j) d[j] = control_points_[k - p + j];
  for (int r = 1; r <= p; ++r) {
    for (int j = p; j >= r; --j) {
      const std::size_t i = k - p + j;
      const double denom = knots_[i + p - r + 1] - knots_[i];
      const double alpha = denom > 0.0 ? (t - knots_[i]) / denom : 0.0;
      d[j] = (1.0 - alpha) * d[j - 1] + alpha * d[j];
    }
  }
  return d[p];
}

BSpline BSpline::derivativeCurve() const {
  if (degree_ == 0) {
    return BSpline(0, std::vector<Vec3>(control_points_.size(), Vec3::Zero()), knots_);
  }
  const int p = degree_;
  std::vector<Vec3> q;
  q.reserve(control_points_.size() - 1);
  for (std::size_t i = 0; i + 1 < control_points_.size(); ++i) {
    const double denom = knots_[i + p + 1] - knots_[i + 1];
    q.push_back(denom > 0.0 ? Vec3(p * (control_points_[i + 1] - control_points_[i]) / denom)
                            : Vec3::Zero());
  }
  return BSpline(p - 1, std::move(q), std::vector<double>(knots_.begin() + 1, knots_.end() - 1));
}

Vec3 BSpline::derivative(double t, int k) const {
  if (k <= 0) return eval(t);
  if (k > degree_) return Vec3::Zero();
  BSpline d = derivativeCurve();
  for (int i = 1; i < k; ++i) d = d.derivativeCurve();
  return d.eval(t);
}

double BSpline::hullNormBound() const {
  double m = 0.0;
  for (const Vec3& p : control_points_) m = std::max(m, p.norm());
  return m;
}

namespace {

/// Halvings of one Bézier piece before its control-point bound is accepted as it is.
constexpr int kMaxSubdivisionDepth = 30;

struct BezierPiece {
  std::vector<Vec3> points;
  int depth = 0;
};

double endNorm(const BezierPiece& b) {
  return std::max(b.points.front().norm(), b.points.back().norm());
}

double pointsNorm(const BezierPiece& b) {
  double m = 0.0;
  for (const Vec3& p : b.points) m = std::max(m, p.norm());
  return m;
}

/// de Casteljau at the middle of the piece: the two halves' control points.
std::pair<BezierPiece, BezierPiece> halved(const BezierPiece& b) {
  std::vector<Vec3> work = b.points;
  const std::size_t n = work.size();
  BezierPiece left{std::vector<Vec3>(n), b.depth + 1};
  BezierPiece right{std::vector<Vec3>(n), b.depth + 1};
  left.points[0] = work[0];
  right.points[n - 1] = work[n - 1];
  for (std::size_t r = 1; r < n; ++r) {
    for (std::size_t j = 0; j + r < n; ++j) work[j] = 0.5 * (work[j] + work[j + 1]);
    left.points[r] = work[0];
    right.points[n - 1 - r] = work[n - 1 - r];
  }
  return {std::move(left), std::move(right)};
}

}  // namespace

std::vector<BSpline::SpanBound> BSpline::spanNormBounds(double relative_tolerance) const {
  const int p = degree_;
  const std::size_t last = knots_.size() - 1;
  const bool clamped = knots_.front() == tBegin() && knots_.back() == tEnd();
  if (!clamped || p == 0 || relative_tolerance <= 0.0) {
    return {SpanBound{tBegin(), tEnd(), hullNormBound()}};
  }
  // Bézier form: every interior knot at multiplicity p.
  BSpline bez = *this;
  for (std::size_t k = p + 1; k < last - p; ++k) {
    const double u = knots_[k];
    if (u == knots_[k - 1]) continue;
    const long have = std::count(bez.knots_.begin(), bez.knots_.end(), u);
    if (have < p) bez = bez.withKnotInserted(u, p - static_cast<int>(have));
  }
  const std::vector<double>& U = bez.knots_;
  std::vector<std::pair<SpanBound, BezierPiece>> pieces;
  double found = 0.0;  // largest ‖C‖ at a piece end: a lower bound on the true maximum
  for (std::size_t k = p; k + p + 1 < U.size(); ++k) {
    if (!(U[k + 1] > U[k])) continue;
    BezierPiece b{std::vector<Vec3>(bez.control_points_.begin() + static_cast<long>(k) - p,
                                    bez.control_points_.begin() + static_cast<long>(k) + 1),
                  0};
    found = std::max(found, endNorm(b));
    pieces.push_back({SpanBound{U[k], U[k + 1], 0.0}, std::move(b)});
  }
  std::vector<SpanBound> out;
  out.reserve(pieces.size());
  for (auto& [span, piece] : pieces) {
    std::vector<BezierPiece> stack{std::move(piece)};
    while (!stack.empty()) {
      BezierPiece b = std::move(stack.back());
      stack.pop_back();
      const double upper = pointsNorm(b);
      const double lower = endNorm(b);
      found = std::max(found, lower);
      if (upper <= (1.0 + relative_tolerance) * std::max(lower, found) ||
          b.depth >= kMaxSubdivisionDepth) {
        span.bound = std::max(span.bound, upper);
        continue;
      }
      auto halves = halved(b);
      stack.push_back(std::move(halves.first));
      stack.push_back(std::move(halves.second));
    }
    out.push_back(span);
  }
  return out;
}

double BSpline::refinedHullNormBound(double relative_tolerance) const {
  double m = 0.0;
  for (const SpanBound& s : spanNormBounds(relative_tolerance)) m = std::max(m, s.bound);
  return m;
}

BSpline BSpline::scaledInTime(double pivot, double factor) const {
  if (!(factor > 0.0) || !std::isfinite(factor)) {
    throw std::invalid_argument("BSpline::scaledInTime: factor must be positive and finite");
  }
  std::vector<double> k = knots_;
  for (double& u : k) u = pivot + factor * (u - pivot);
  return BSpline(degree_, control_points_, std::move(k));
}

BSpline BSpline::shiftedInTime(double delta_s) const {
  std::vector<double> k = knots_;
  for (double& u : k) u += delta_s;
  return BSpline(degree_, control_points_, std::move(k));
}

BSpline BSpline::withKnotsShiftedAfterStart(double delta_s) const {
  if (!(delta_s >= 0.0) || !std::isfinite(delta_s)) {
    throw std::invalid_argument("BSpline::withKnotsShiftedAfterStart: delta must be finite, >= 0");
  }
  std::vector<double> k = knots_;
  for (std::size_t i = static_cast<std::size_t>(degree_) + 1; i < k.size(); ++i) k[i] += delta_s;
  return BSpline(degree_, control_points_, std::move(k));
}

BSpline BSpline::withKnotInserted(double t, int times) const {
  if (!(t >= tBegin() && t <= tEnd()) || times < 0) {
    throw std::invalid_argument("BSpline::withKnotInserted: knot outside the domain");
  }
  std::vector<Vec3> P = control_points_;
  std::vector<double> U = knots_;
  const int p = degree_;
  for (int r = 0; r < times; ++r) {
    // Span k with U[k] <= t < U[k+1], clamped into the domain's last span at tEnd.
    std::size_t k = static_cast<std::size_t>(std::upper_bound(U.begin(), U.end(), t) - U.begin());
    k = std::min(k, U.size() - 1 - static_cast<std::size_t>(p)) - 1;
    std::vector<Vec3> Q(P.size() + 1);
    for (std::size_t i = 0; i < Q.size(); ++i) {
      if (i + p <= k) {
        Q[i] = P[i];
      } else if (i > k) {
        Q[i] = P[i - 1];
      } else {
        const double a = (t - U[i]) / (U[i + p] - U[i]);
        Q[i] = (1.0 - a) * P[i - 1] + a * P[i];
      }
    }
    U.insert(U.begin() + static_cast<long>(k) + 1, t);
    P = std::move(Q);
  }
  return BSpline(degree_, std::move(P), std::move(U));
}

BSpline BSpline::splitAt(double t, std::size_t* first) const {
  if (!(t > tBegin() && t < tEnd())) {
    throw std::invalid_argument("BSpline: split time not inside the domain");
  }
  const long have = std::count(knots_.begin(), knots_.end(), t);
  BSpline full = withKnotInserted(t, std::max(0, degree_ - static_cast<int>(have)));
  // First index of t: the control point before it is C(t).
  const std::vector<double>& U = full.knots();
  *first = static_cast<std::size_t>(std::lower_bound(U.begin(), U.end(), t) - U.begin());
  return full;
}

BSpline BSpline::headUntil(double t) const {
  std::size_t j = 0;
  const BSpline full = splitAt(t, &j);
  const std::vector<double>& U = full.knots();
  std::vector<double> knots(U.begin(), U.begin() + static_cast<long>(j) + degree_);
  knots.push_back(t);
  std::vector<Vec3> ctrl(full.controlPoints().begin(),
                         full.controlPoints().begin() + static_cast<long>(j));
  return BSpline(degree_, std::move(ctrl), std::move(knots));
}

BSpline BSpline::tailFrom(double t) const {
  std::size_t j = 0;
  const BSpline full = splitAt(t, &j);
  const std::vector<double>& U = full.knots();
  std::vector<double> knots{t};
  knots.insert(knots.end(), U.begin() + static_cast<long>(j), U.end());
  std::vector<Vec3> ctrl(full.controlPoints().begin() + static_cast<long>(j) - 1,
                         full.controlPoints().end());
  return BSpline(degree_, std::move(ctrl), std::move(knots));
}

BSpline BSpline::joinedWith(const BSpline& tail) const {
  if (tail.degree_ != degree_ || std::abs(tail.tBegin() - tEnd()) > 1e-9 ||
      (tail.control_points_.front() - control_points_.back()).norm() > 1e-6) {
    throw std::invalid_argument("BSpline::joinedWith: tail does not start where this curve ends");
  }
  std::vector<double> knots(knots_.begin(), knots_.end() - 1);
  knots.insert(knots.end(), tail.knots_.begin() + degree_ + 1, tail.knots_.end());
  std::vector<Vec3> ctrl = control_points_;
  ctrl.insert(ctrl.end(), tail.control_points_.begin() + 1, tail.control_points_.end());
  return BSpline(degree_, std::move(ctrl), std::move(knots));
}

std::vector<std::vector<double>> basisFunctionDerivatives(const std::vector<double>& U, int p,
                                                          std::size_t span, double t,
                                                          int n_derivs) {
  const std::size_t i = span;
  std::vector<std::vector<double>> ndu(p + 1, std::vector<double>(p + 1, 0.0));
  std::vector<double> left(p + 1, 0.0), right(p + 1, 0.0);
  ndu[0][0] = 1.0;
  for (int j = 1; j <= p; ++j) {
    left[j] = t - U[i + 1 - j];
    right[j] = U[i + j] - t;
    double saved = 0.0;
    for (int r = 0; r < j; ++r) {
      ndu[j][r] = right[r + 1] + left[j - r];
      const double temp = ndu[j][r] != 0.0 ? ndu[r][j - 1] / ndu[j][r] : 0.0;
      ndu[r][j] = saved + right[r + 1] * temp;
      saved = left[j - r] * temp;
    }
    ndu[j][j] = saved;
  }
  std::vector<std::vector<double>> ders(n_derivs + 1, std::vector<double>(p + 1, 0.0));
  for (int j = 0; j <= p; ++j) ders[0][j] = ndu[j][p];
  std::vector<std::vector<double>> a(2, std::vector<double>(p + 1, 0.0));
  for (int r = 0; r <= p; ++r) {
    int s1 = 0, s2 = 1;
    a[0][0] = 1.0;
    for (int k = 1; k <= n_derivs; ++k) {
      double d = 0.0;
      const int rk = r - k, pk = p - k;
      if (r >= k) {
        a[s2][0] = ndu[pk + 1][rk] != 0.0 ? a[s1][0] / ndu[pk + 1][rk] : 0.0;
        d = a[s2][0] * ndu[rk][pk];
      }
      const int j1 = rk >= -1 ? 1 : -rk;
      const int j2 = (r - 1 <= pk) ? k - 1 : p - r;
      for (int j = j1; j <= j2; ++j) {
        a[s2][j] =
            ndu[pk + 1][rk + j] != 0.0 ? (a[s1][j] - a[s1][j - 1]) / ndu[pk + 1][rk + j] : 0.0;
        d += a[s2][j] * ndu[rk + j][pk];
      }
      if (r <= pk) {
        a[s2][k] = ndu[pk + 1][r] != 0.0 ? -a[s1][k - 1] / ndu[pk + 1][r] : 0.0;
        d += a[s2][k] * ndu[r][pk];
      }
      ders[k][r] = d;
      std::swap(s1, s2);
    }
  }
  int factor = p;
  for (int k = 1; k <= n_derivs; ++k) {
    for (int j = 0; j <= p; ++j) ders[k][j] *= factor;
    factor *= (p - k);
  }
  return ders;
}

}  // namespace swarm::spline
