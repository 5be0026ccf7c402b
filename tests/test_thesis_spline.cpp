/// The thesis's §3.2 construction: the four placement cases on hand-made paths, the curve through
/// every waypoint, C² everywhere, collinear equidistant triples, the uniform knots of Ch. 4.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

#include "swarm/core/random.h"
#include "swarm/spline/thesis_spline.h"

namespace swarm::spline {
namespace {

void expectPoint(const Vec3& got, const Vec3& want, const std::string& what) {
  EXPECT_LT((got - want).norm(), 1e-12)
      << what << ": " << got.transpose() << " vs " << want.transpose();
}

// W1 (0,0,0), W2 (3,0,0), W3 (3,6,0), W4 (9,6,0): L = 3, 6, 6; d2 = 1, d3 = 2.
const std::vector<Vec3> kFour{{0, 0, 0}, {3, 0, 0}, {3, 6, 0}, {9, 6, 0}};

TEST(ThesisPolygon, FirstWaypointExtendsTheSecondSegment) {
  const std::vector<Vec3> P = thesisControlPolygon(kFour);
  ASSERT_EQ(P.size(), 10u);  // 3n − 2
  // §3.2.1: b1 on the second segment's extension at d2 = 1 before W2, a1 at d2 from W1 towards b1.
  expectPoint(P[2], Vec3(3, -1, 0), "b1");
  expectPoint(P[1], Vec3(3, -1, 0) / std::sqrt(10.0), "a1");
}

TEST(ThesisPolygon, EvenWaypointPlacesBothPointsOnItsSegment) {
  const std::vector<Vec3> P = thesisControlPolygon(kFour);
  // §3.2.2: a2 at d2 = 1 after W2, b2 at d3 = 2 before W3, both on the segment W2–W3.
  expectPoint(P[4], Vec3(3, 1, 0), "a2");
  expectPoint(P[5], Vec3(3, 4, 0), "b2");
}

TEST(ThesisPolygon, OddWaypointExtendsItsNeighbourSegments) {
  // W5 above W4: k = 3 is odd and not second-last.
  const std::vector<Vec3> w{{0, 0, 0}, {3, 0, 0}, {3, 6, 0}, {9, 6, 0}, {9, 6, 6}};
  const std::vector<Vec3> P = thesisControlPolygon(w);
  ASSERT_EQ(P.size(), 13u);
  // §3.2.3: a3 continues the segment W2–W3 past W3 by d3 = 2; b3 is the segment W4–W5 extended
  // back past W4 by d4 = 2.
  expectPoint(P[7], Vec3(3, 8, 0), "a3");
  expectPoint(P[8], Vec3(9, 6, -2), "b3");
  // §3.2.4, even second-last W4: a4 at d4 = 2 on W4–W5, b4 a third of L4 = 6 before W5.
  expectPoint(P[10], Vec3(9, 6, 2), "a4");
  expectPoint(P[11], Vec3(9, 6, 4), "b4");
}

TEST(ThesisPolygon, OddSecondLastWaypointIsTheFirstRuleReversed) {
  const std::vector<Vec3> P = thesisControlPolygon(kFour);
  // §3.2.4, odd W3: a3 continues W2–W3 past W3 by d3 = 2; b3 at d3 from W4 towards a3.
  expectPoint(P[7], Vec3(3, 8, 0), "a3");
  expectPoint(P[8], Vec3(9, 6, 0) + 2.0 * Vec3(-6, 2, 0).normalized(), "b3");
}

TEST(ThesisPolygon, EvenSecondLastWaypointEndsAtAThirdOfTheLastSegment) {
  const std::vector<Vec3> w{{0, 0, 0}, {3, 0, 0}, {3, 6, 0}};
  const std::vector<Vec3> P = thesisControlPolygon(w);
  ASSERT_EQ(P.size(), 7u);
  expectPoint(P[4], Vec3(3, 1, 0), "a2");
  expectPoint(P[5], Vec3(3, 4, 0), "b2");
}

TEST(ThesisPolygon, CoincidentWaypointsAreRefused) {
  EXPECT_THROW(thesisControlPolygon({{0, 0, 0}, {0, 0, 0}, {1, 0, 0}}), std::invalid_argument);
  EXPECT_THROW(thesisControlPolygon({{0, 0, 0}}), std::invalid_argument);
}

/// Random 3D paths of 2 to 12 waypoints with segments of 0.5 to 6 m.
std::vector<std::vector<Vec3>> randomPaths() {
  SeededRng rng(2024);
  std::vector<std::vector<Vec3>> out;
  for (int n = 2; n <= 12; ++n) {
    for (int rep = 0; rep < 10; ++rep) {
      std::vector<Vec3> w{Vec3::Zero()};
      for (int k = 1; k < n; ++k) {
        const Vec3 dir = Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
        w.push_back(w.back() + rng.uniform(0.5, 6.0) * dir.normalized());
      }
      out.push_back(std::move(w));
    }
  }
  return out;
}

TEST(ThesisSpline, PassesThroughEveryWaypoint) {
  for (const std::vector<Vec3>& w : randomPaths()) {
    const BSpline s = thesisSpline(w, 0.0, 10.0);
    const std::vector<double> t = thesisWaypointTimes(s);
    ASSERT_EQ(t.size(), w.size());
    for (std::size_t k = 0; k < w.size(); ++k) {
      EXPECT_LT((s.eval(t[k]) - w[k]).norm(), 1e-9) << "waypoint " << k + 1 << " of " << w.size();
    }
  }
}

TEST(ThesisSpline, IsCurvatureContinuousAtEveryKnot) {
  for (const std::vector<Vec3>& w : randomPaths()) {
    const BSpline s = thesisSpline(w, 0.0, 10.0);
    const BSpline v = s.derivativeCurve();
    const BSpline a = v.derivativeCurve();
    const std::vector<double>& U = s.knots();
    for (std::size_t i = 4; i + 4 < U.size(); ++i) {
      const double eps = 1e-9;
      EXPECT_LT((v.eval(U[i] - eps) - v.eval(U[i] + eps)).norm(), 1e-6) << "C1 at knot " << i;
      EXPECT_LT((a.eval(U[i] - eps) - a.eval(U[i] + eps)).norm(), 1e-5) << "C2 at knot " << i;
    }
  }
}

TEST(ThesisSpline, InteriorWaypointsSitInCollinearEquidistantTriples) {
  for (const std::vector<Vec3>& w : randomPaths()) {
    const std::vector<Vec3> P = thesisControlPolygon(w);
    for (std::size_t k = 2; k < w.size(); ++k) {
      const std::size_t i = 3 * k - 3;
      const Vec3 before = P[i] - P[i - 1];
      const Vec3 after = P[i + 1] - P[i];
      EXPECT_NEAR(before.norm(), after.norm(), 1e-12) << "equidistant at waypoint " << k;
      EXPECT_LT(before.cross(after).norm(), 1e-12) << "collinear at waypoint " << k;
      EXPECT_GT(before.dot(after), 0.0) << "the waypoint lies between its neighbours";
    }
  }
}

TEST(ThesisSpline, KnotsAreChapterFoursUniformVector) {
  // Ch. 4: 16 control points (six waypoints) over [0, 10]; the thesis prints them cut to three
  // decimals.
  const std::vector<double> printed{0,     0,     0,     0,     0.769, 1.538, 2.307,
                                    3.076, 3.846, 4.615, 5.384, 6.153, 6.923, 7.692,
                                    8.461, 9.230, 10,    10,    10,    10};
  const std::vector<double> U = clampedUniformKnots(16, 0.0, 10.0);
  ASSERT_EQ(U.size(), printed.size());
  for (std::size_t i = 0; i < U.size(); ++i) {
    EXPECT_DOUBLE_EQ(std::floor(U[i] * 1000.0 + 1e-9) / 1000.0, printed[i]) << "knot " << i;
  }
}

TEST(ThesisSpline, FittedDurationKeepsTheLimitsAndIsTight) {
  FitOptions o;
  o.v_max_mps = 2.0;
  o.a_max_mps2 = 1.5;
  for (const std::vector<Vec3>& w : randomPaths()) {
    const std::optional<BSpline> s = fitThesisSpline(w, o);
    ASSERT_TRUE(s);
    const LimitBounds b = limitBounds(*s, o.bound_relative_tolerance);
    EXPECT_LE(b.speed_mps, o.v_max_mps);
    EXPECT_LE(b.accel_mps2, o.a_max_mps2);
    EXPECT_TRUE(b.speed_mps > 0.999 * o.v_max_mps || b.accel_mps2 > 0.999 * o.a_max_mps2)
        << "one limit is reached";
  }
}

TEST(ThesisSpline, FixedDurationIsRefusedWhenItBreaksALimit) {
  FitOptions o;
  o.v_max_mps = 1.0;
  o.a_max_mps2 = 1.0;
  const std::vector<Vec3> w{{0, 0, 0}, {20, 0, 0}};
  EXPECT_FALSE(fitThesisSpline(w, o, 0.0, 10.0)) << "20 m in 10 s needs 2 m/s";
  const std::optional<BSpline> slow = fitThesisSpline(w, o, 0.0, 40.0);
  ASSERT_TRUE(slow);
  EXPECT_DOUBLE_EQ(slow->tEnd(), 40.0);
}

TEST(ThesisSpline, KnotShiftIsUndoneForRankingAndNothingElse) {
  const BSpline base = thesisSpline(kFour, 0.0, 10.0);
  const BSpline shifted = base.withKnotsShiftedAfterStart(1.5);
  const std::vector<double> undone = withoutKnotShift(shifted).knots();
  ASSERT_EQ(undone.size(), base.knots().size());
  for (std::size_t i = 0; i < undone.size(); ++i) EXPECT_NEAR(undone[i], base.knots()[i], 1e-12);
  EXPECT_EQ(withoutKnotShift(base).knots(), base.knots());
  const BSpline stretched = base.scaledInTime(0.0, 2.0);
  EXPECT_EQ(withoutKnotShift(stretched).knots(), stretched.knots()) << "uniform: no shift";
  const BSpline spliced = base.withKnotInserted(3.3, 1);
  EXPECT_EQ(withoutKnotShift(spliced).knots(), spliced.knots()) << "not uniform: left alone";
}

/// Largest distance from a point of `a` to the path of `b`: `a` at n + 1 points uniform in its
/// parameter, each against the polyline through n + 1 such points of `b` (segment distance, so
/// the polyline's chord error, below 0.1 mm here, is the only error besides the sampling).
double farthestFromPath(const BSpline& a, const BSpline& b, int n) {
  std::vector<Vec3> q(n + 1);
  for (int j = 0; j <= n; ++j) q[j] = b.eval(b.tBegin() + b.duration() * j / n);
  double worst = 0.0;
  for (int i = 0; i <= n; ++i) {
    const Vec3 p = a.eval(a.tBegin() + a.duration() * i / n);
    double best = std::numeric_limits<double>::infinity();
    for (int j = 0; j < n; ++j) {
      const Vec3 s = q[j + 1] - q[j];
      const double t = std::clamp((p - q[j]).dot(s) / s.squaredNorm(), 0.0, 1.0);
      best = std::min(best, (q[j] + t * s - p).norm());
    }
    worst = std::max(worst, best);
  }
  return worst;
}

/// How far the knot shift moves the path: the larger one-sided distance, both ways.
double pathMoved(const BSpline& base, const BSpline& shifted) {
  constexpr int kSamples = 2000;
  return std::max(farthestFromPath(shifted, base, kSamples),
                  farthestFromPath(base, shifted, kSamples));
}

/// configs/scenarios/thesis_table41.yaml's five six-waypoint routes (start, four via, goal).
const std::vector<std::vector<Vec3>> kTable41Routes{
    {{0, -2, 2}, {2, -1.5, 2}, {8, 0, 2}, {16, 0, 2}, {22, -1.5, 2}, {24, -2, 2}},
    {{0, 8, 2}, {2, 8.5, 2}, {8, 9, 2}, {16, 9, 2}, {22, 8.5, 2}, {24, 8, 2}},
    {{0, 2, 2}, {2, 1.5, 2}, {8, 0, 2}, {16, 0, 2}, {22, 1.5, 2}, {24, 2, 2}},
    {{-1, -4, 2}, {1.5, -3.2, 2}, {8, 0, 2}, {16, 0, 2}, {22, -3.5, 2}, {24, -4.5, 2}},
    {{-1, 4, 2}, {1.5, 3.2, 2}, {8, 0, 2}, {16, 0, 2}, {22, 3.5, 2}, {24, 4.5, 2}}};

TEST(ThesisSpline, KnotShiftMovesTable41PathsByTheDocumentedMillimetres) {
  // docs/architecture.md ("Rescaling"): on Table 4-1's setting (the five routes over uniform
  // [0, 10] knots, δ = 0.5, 1.0, 1.5) the shift moves a path by at most 6.8 mm (vehicles 4 and 5
  // at δ = 1.5), nothing where the first legs are straight (vehicles 1 and 3: the curve only
  // slides along them). The moved part lies in the first p + 1 spans. These are the curves the
  // safety checks see: the conflict check and RescaleOptions::admissible (limits, clearance)
  // take the shifted curve itself, so the millimetres are checked, never assumed away.
  constexpr double kTolM = 0.05e-3;
  const std::vector<double> deltas{0.5, 1.0, 1.5};
  const std::vector<std::vector<double>> moved_mm{
      {0.0, 0.0, 0.0}, {2.47, 4.37, 5.82}, {0.0, 0.0, 0.0}, {2.88, 5.09, 6.78}, {2.88, 5.09, 6.78}};
  for (std::size_t v = 0; v < kTable41Routes.size(); ++v) {
    const BSpline base = thesisSpline(kTable41Routes[v], 0.0, 10.0);
    ASSERT_EQ(base.controlPoints().size(), 16u);
    for (std::size_t k = 0; k < deltas.size(); ++k) {
      const BSpline shifted = base.withKnotsShiftedAfterStart(deltas[k]);
      EXPECT_NEAR(pathMoved(base, shifted), moved_mm[v][k] * 1e-3, kTolM)
          << "vehicle " << v + 1 << ", δ " << deltas[k];
      // From knot u_{2p+1} on the shifted curve is the base curve δ later.
      for (double t = shifted.knots()[7]; t <= shifted.tEnd(); t += 0.05) {
        EXPECT_LT((shifted.eval(t) - base.eval(t - deltas[k])).norm(), 1e-12) << t;
      }
    }
  }
}

TEST(ThesisSpline, KnotShiftLowersTheLaunchSpeedStepButDoesNotRemoveIt) {
  // The thesis curve starts moving, at C'(u_p) = 3·(P_1 − P_0)/(u_{p+1} − u_p): a vehicle
  // hovering at its start steps to that speed. The shift lengthens u_{p+1} − u_p by δ, so the
  // step shrinks (vehicle 5 of Table 4-1: 3.41 m/s, then 2.07, 1.48, 1.16 m/s) but stays, and the
  // speed bound that the limits check certifies covers it and never grows.
  const BSpline base = thesisSpline(kTable41Routes[4], 0.0, 10.0);
  const double leg = (base.controlPoints()[1] - base.controlPoints()[0]).norm();
  const double h = 10.0 / 13.0;
  EXPECT_NEAR(base.derivative(base.tBegin(), 1).norm(), 3.0 * leg / h, 1e-9);
  EXPECT_NEAR(base.derivative(base.tBegin(), 1).norm(), 3.41, 0.005);
  const double base_bound = limitBounds(base, 1e-3).speed_mps;
  double previous = base.derivative(base.tBegin(), 1).norm();
  for (double delta : {0.5, 1.0, 1.5}) {
    const BSpline shifted = base.withKnotsShiftedAfterStart(delta);
    const double launch = shifted.derivative(shifted.tBegin(), 1).norm();
    EXPECT_NEAR(launch, 3.0 * leg / (h + delta), 1e-9) << delta;
    EXPECT_LT(launch, previous) << delta;
    EXPECT_GT(launch, 1.0) << "still a step from rest at δ " << delta;
    previous = launch;
    const double bound = limitBounds(shifted, 1e-3).speed_mps;
    EXPECT_GE(bound, launch);
    EXPECT_LE(bound, base_bound * (1.0 + 1e-3));
  }
}

}  // namespace
}  // namespace swarm::spline
