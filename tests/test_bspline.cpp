#include <gtest/gtest.h>

#include <cmath>

#include "swarm/core/random.h"
#include "swarm/spline/bspline.h"
#include "swarm/spline/time_scaling.h"
#include "swarm/spline/trajectory_fit.h"

namespace swarm::spline {
namespace {

/// Oracle: C(t) = Σ N_i(t)·P_i with Cox–de Boor recursion written from the definition.
double coxDeBoor(const std::vector<double>& U, int i, int p, double t, bool last_span) {
  if (p == 0) {
    if (last_span) return (U[i] <= t && t <= U[i + 1] && U[i] < U[i + 1]) ? 1.0 : 0.0;
    return (U[i] <= t && t < U[i + 1]) ? 1.0 : 0.0;
  }
  double v = 0.0;
  if (U[i + p] > U[i]) v += (t - U[i]) / (U[i + p] - U[i]) * coxDeBoor(U, i, p - 1, t, last_span);
  if (U[i + p + 1] > U[i + 1]) {
    v += (U[i + p + 1] - t) / (U[i + p + 1] - U[i + 1]) * coxDeBoor(U, i + 1, p - 1, t, last_span);
  }
  return v;
}

std::vector<Vec3> randomWaypoints(SeededRng& rng, int n) {
  std::vector<Vec3> w;
  for (int i = 0; i < n; ++i) {
    w.emplace_back(rng.uniform(0, 10), rng.uniform(0, 10), rng.uniform(0, 3));
  }
  return w;
}

TEST(BSpline, DeBoorMatchesBasisDefinition) {
  SeededRng rng(3);
  const std::vector<double> U = {0, 0, 0, 0, 0.5, 1.5, 2.0, 3.5, 3.5, 3.5, 3.5};
  const BSpline s(3, randomWaypoints(rng, 7), U);
  for (double t = 0.0; t <= 3.5; t += 0.01) {
    Vec3 oracle = Vec3::Zero();
    for (int i = 0; i < 7; ++i) {
      oracle += coxDeBoor(U, i, 3, t, t >= 3.5) * s.controlPoints()[i];
    }
    EXPECT_LT((s.eval(t) - oracle).norm(), 1e-12) << "t=" << t;
  }
}

TEST(BSpline, DerivativesMatchFiniteDifferences) {
  SeededRng rng(4);
  const BSpline s(3, randomWaypoints(rng, 8), {0, 0, 0, 0, 1, 2, 2.5, 4, 5, 5, 5, 5});
  const double h = 1e-5;
  for (double t = 0.1; t < 4.9; t += 0.173) {
    const Vec3 fd1 = (s.eval(t + h) - s.eval(t - h)) / (2 * h);
    const Vec3 fd2 = (s.derivative(t + h, 1) - s.derivative(t - h, 1)) / (2 * h);
    EXPECT_LT((s.derivative(t, 1) - fd1).norm(), 1e-6);
    EXPECT_LT((s.derivative(t, 2) - fd2).norm(), 1e-5);
  }
}

TEST(BSpline, ValidateNamesTheProblem) {
  const std::vector<Vec3> pts(5, Vec3::Zero());
  EXPECT_NE(BSpline::validate(3, pts, {0, 0, 0, 0, 1, 1, 1, 1}).find("knots"), std::string::npos);
  EXPECT_NE(BSpline::validate(3, pts, {0, 0, 0, 0, 2, 1, 1, 1, 1}).find("non-decreasing"),
            std::string::npos);
  EXPECT_NE(BSpline::validate(3, pts, {0, 0, 0, 0, NAN, 1, 1, 1, 1}).find("non-finite"),
            std::string::npos);
  EXPECT_EQ(BSpline::validate(3, pts, {0, 0, 0, 0, 0.5, 1, 1, 1, 1}), "");
  EXPECT_THROW(BSpline(3, pts, {0, 0, 0, 1}), std::invalid_argument);
}

class FitTest : public ::testing::TestWithParam<int> {};

TEST_P(FitTest, PassesThroughWaypointsWithC2AndRestEnds) {
  SeededRng rng(100 + GetParam());
  const std::vector<Vec3> w = randomWaypoints(rng, GetParam());
  std::vector<double> times{0.0};
  for (std::size_t i = 1; i < w.size(); ++i) times.push_back(times.back() + 1.0 + rng.uniform01());
  const BSpline s = interpolateWaypoints(w, times);
  for (std::size_t i = 0; i < w.size(); ++i) EXPECT_LT((s.eval(times[i]) - w[i]).norm(), 1e-9);
  EXPECT_LT(s.derivative(times.front(), 1).norm(), 1e-9);
  EXPECT_LT(s.derivative(times.front(), 2).norm(), 1e-9);
  EXPECT_LT(s.derivative(times.back(), 1).norm(), 1e-9);
  EXPECT_LT(s.derivative(times.back(), 2).norm(), 1e-9);
  // C² at every interior knot: left and right limits of velocity and acceleration agree.
  const double e = 1e-7;
  for (std::size_t k = 4; k + 4 < s.knots().size(); ++k) {
    const double u = s.knots()[k];
    EXPECT_LT((s.derivative(u - e, 1) - s.derivative(u + e, 1)).norm(), 1e-4);
    EXPECT_LT((s.derivative(u - e, 2) - s.derivative(u + e, 2)).norm(), 1e-4);
  }
}

INSTANTIATE_TEST_SUITE_P(WaypointCounts, FitTest, ::testing::Values(2, 3, 4, 5, 8, 13, 30));

TEST(TimedFit, RespectsSpeedAndAccelerationLimitsDensely) {
  for (int seed = 0; seed < 20; ++seed) {
    SeededRng rng(seed);
    const std::vector<Vec3> w = randomWaypoints(rng, 2 + seed % 9);
    FitOptions o;
    o.v_max_mps = 1.0 + 0.1 * seed;
    o.a_max_mps2 = 0.5 + 0.2 * seed;
    const auto s = fitTimedSpline(w, o);
    ASSERT_TRUE(s);
    for (double t = s->tBegin(); t <= s->tEnd(); t += s->duration() / 5000) {
      EXPECT_LE(s->derivative(t, 1).norm(), o.v_max_mps * (1 + 1e-9));
      EXPECT_LE(s->derivative(t, 2).norm(), o.a_max_mps2 * (1 + 1e-9));
    }
    for (const Vec3& p : w) {
      double best = 1e9;
      for (double t = s->tBegin(); t <= s->tEnd(); t += s->duration() / 20000) {
        best = std::min(best, (s->eval(t) - p).norm());
      }
      EXPECT_LT(best, 0.01);
    }
  }
}

TEST(TimedFit, RejectsDegenerateInput) {
  EXPECT_FALSE(fitTimedSpline({Vec3::Zero()}, FitOptions{}));
  EXPECT_FALSE(fitTimedSpline({Vec3::Zero(), Vec3::Zero()}, FitOptions{}));
}

TEST(TimeScaling, DelayKeepsGeometryAndLimits) {
  SeededRng rng(9);
  FitOptions o;
  const auto s = fitTimedSpline(randomWaypoints(rng, 6), o);
  ASSERT_TRUE(s);
  const double t_point = s->tBegin() + 0.6 * s->duration();
  const BSpline d = delayPassage(*s, t_point, 7.5);
  EXPECT_NEAR(d.duration() - s->duration(), 7.5 / 0.6, 1e-9);
  // Where the vehicle was at t_point it now is at t_point + delay.
  EXPECT_LT((d.eval(t_point + 7.5) - s->eval(t_point)).norm(), 1e-9);
  // The sampled path is the same set of points: every sample of one lies on the other.
  const double factor = stretchFactorFor(*s, t_point, 7.5);
  for (double u = 0.0; u <= 1.0; u += 0.001) {
    const double t = s->tBegin() + u * s->duration();
    EXPECT_LT((d.eval(s->tBegin() + factor * (t - s->tBegin())) - s->eval(t)).norm(), 1e-9);
  }
  for (double t = d.tBegin(); t <= d.tEnd(); t += d.duration() / 3000) {
    EXPECT_LE(d.derivative(t, 1).norm(), o.v_max_mps);
    EXPECT_LE(d.derivative(t, 2).norm(), o.a_max_mps2);
  }
  EXPECT_THROW(delayPassage(*s, s->tBegin(), 1.0), std::invalid_argument);
  EXPECT_THROW(delayPassage(*s, t_point, -1.0), std::invalid_argument);
}

}  // namespace
}  // namespace swarm::spline

namespace swarm::spline {
namespace {

BSpline wiggly() {
  return BSpline(
      3,
      {Vec3(0, 0, 0), Vec3(1, 2, 0), Vec3(3, -1, 1), Vec3(4, 0, 2), Vec3(6, 3, 1), Vec3(7, 1, 0)},
      {0, 0, 0, 0, 1.0, 2.5, 4, 4, 4, 4});
}

TEST(BSplineSplit, KnotInsertionKeepsTheCurve) {
  const BSpline c = wiggly();
  for (double u : {0.5, 1.0, 3.9}) {
    const BSpline d = c.withKnotInserted(u, 2);
    EXPECT_EQ(d.controlPoints().size(), c.controlPoints().size() + 2);
    for (double t = 0.0; t <= 4.0; t += 0.01) {
      EXPECT_LT((d.eval(t) - c.eval(t)).norm(), 1e-12) << u << " " << t;
      EXPECT_LT((d.derivative(t, 1) - c.derivative(t, 1)).norm(), 1e-9);
    }
  }
}

TEST(BSplineSplit, HeadAndTailCoverTheCurveAndJoinBack) {
  const BSpline c = wiggly();
  for (double u : {0.3, 1.0, 2.5, 3.7}) {
    const BSpline head = c.headUntil(u);
    const BSpline tail = c.tailFrom(u);
    EXPECT_DOUBLE_EQ(head.tBegin(), 0.0);
    EXPECT_DOUBLE_EQ(head.tEnd(), u);
    EXPECT_DOUBLE_EQ(tail.tBegin(), u);
    EXPECT_DOUBLE_EQ(tail.tEnd(), 4.0);
    const BSpline joined = head.joinedWith(tail);
    for (double t = 0.0; t <= 4.0; t += 0.01) {
      const BSpline& piece = t <= u ? head : tail;
      EXPECT_LT((piece.eval(t) - c.eval(t)).norm(), 1e-9) << u << " " << t;
      EXPECT_LT((joined.eval(t) - c.eval(t)).norm(), 1e-9);
      for (int k = 1; k <= 2; ++k) {
        EXPECT_LT((joined.derivative(t, k) - c.derivative(t, k)).norm(), 1e-6) << k << " " << t;
      }
    }
  }
}

TEST(BSplineSplit, JoinRejectsATailThatStartsElsewhere) {
  const BSpline c = wiggly();
  const BSpline head = c.headUntil(2.0);
  EXPECT_THROW((void)head.joinedWith(c.tailFrom(2.5)), std::invalid_argument);
  EXPECT_THROW((void)c.headUntil(4.0), std::invalid_argument);
}

}  // namespace
}  // namespace swarm::spline
