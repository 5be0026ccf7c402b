#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "swarm/core/random.h"
#include "swarm/spline/bspline.h"
#include "swarm/spline/trajectory_fit.h"

namespace swarm::spline {
namespace {

double pathLength(const std::vector<Vec3>& w) {
  double l = 0.0;
  for (std::size_t i = 1; i < w.size(); ++i) l += (w[i] - w[i - 1]).norm();
  return l;
}

/// Brute-force oracle: the largest speed and acceleration found by sampling densely.
struct Sampled {
  double speed_mps = 0.0;
  double accel_mps2 = 0.0;
};
Sampled sampleMaxima(const BSpline& s, int samples) {
  const BSpline vel = s.derivativeCurve();
  const BSpline acc = vel.derivativeCurve();
  Sampled m;
  for (int k = 0; k <= samples; ++k) {
    const double t = s.tBegin() + s.duration() * k / samples;
    m.speed_mps = std::max(m.speed_mps, vel.eval(t).norm());
    m.accel_mps2 = std::max(m.accel_mps2, acc.eval(t).norm());
  }
  return m;
}

/// The limits hold by the oracle and by the certified bound, and the bound is a bound.
void expectWithinLimits(const BSpline& s, const FitOptions& o, const std::string& what) {
  const Sampled m = sampleMaxima(s, 20000);
  const LimitBounds b = limitBounds(s, o.bound_relative_tolerance);
  EXPECT_LE(m.speed_mps, o.v_max_mps + 1e-9) << what;
  EXPECT_LE(m.accel_mps2, o.a_max_mps2 + 1e-9) << what;
  EXPECT_LE(b.speed_mps, o.v_max_mps + 1e-9) << what;
  EXPECT_LE(b.accel_mps2, o.a_max_mps2 + 1e-9) << what;
  EXPECT_GE(b.speed_mps, m.speed_mps - 1e-12) << what;
  EXPECT_GE(b.accel_mps2, m.accel_mps2 - 1e-12) << what;
}

/// 50 Hz position samples over the duration, against control points and knots.
double messageCompression(const BSpline& s) {
  const double message = 24.0 * s.controlPoints().size() + 8.0 * s.knots().size();
  return 50.0 * s.duration() * 24.0 / message;
}

FitOptions unitLimits() {
  FitOptions o;
  o.v_max_mps = 1.0;
  o.a_max_mps2 = 1.0;
  return o;
}

BSpline planned(const std::vector<Vec3>& w, const FitOptions& o) {
  const auto s = fitTimedSpline(withTimingWaypoints(w, o), o);
  EXPECT_TRUE(s);
  return s ? *s : BSpline();
}

TEST(TimeBound, TrapezoidAndTriangle) {
  EXPECT_DOUBLE_EQ(restToRestTimeBound(20.0, 1.0, 1.0), 21.0);
  EXPECT_DOUBLE_EQ(restToRestTimeBound(1.0, 1.0, 1.0), 2.0);
  EXPECT_DOUBLE_EQ(restToRestTimeBound(0.25, 1.0, 1.0), 1.0);
  EXPECT_DOUBLE_EQ(restToRestTimeBound(10.0, 2.0, 0.5), 9.0);
  EXPECT_DOUBLE_EQ(restToRestTimeBound(8.0, 2.0, 0.5), 8.0);
  EXPECT_THROW(restToRestTimeBound(1.0, 0.0, 1.0), std::invalid_argument);
}

TEST(RefinedBound, IsABoundAndTight) {
  SeededRng rng(5);
  for (int k = 0; k < 20; ++k) {
    std::vector<Vec3> pts;
    for (int i = 0; i < 7; ++i) pts.emplace_back(rng.uniform(-3, 3), rng.uniform(-3, 3), 0.0);
    const BSpline c(2, pts, {0, 0, 0, 0.7, 1.1, 2.0, 2.5, 3.0, 3.0, 3.0});
    double sampled = 0.0;
    for (int j = 0; j <= 100000; ++j) sampled = std::max(sampled, c.eval(3.0 * j / 100000).norm());
    const double bound = c.refinedHullNormBound(1e-4);
    EXPECT_GE(bound, sampled - 1e-12);
    EXPECT_LE(bound, sampled * (1.0 + 1e-4) + 1e-9);
    EXPECT_LE(bound, c.hullNormBound() + 1e-12);
    // Per span: each bound covers that span's samples.
    for (const auto& b : c.spanNormBounds(1e-4)) {
      for (int j = 0; j <= 1000; ++j) {
        const double t = b.t_begin_s + (b.t_end_s - b.t_begin_s) * j / 1000;
        EXPECT_LE(c.eval(t).norm(), b.bound + 1e-12);
      }
    }
  }
}

TEST(TimedFit, StraightPathNearTheBound) {
  const FitOptions o = unitLimits();
  const std::vector<Vec3> w{Vec3(0, 0, 1), Vec3(20, 0, 1)};
  const BSpline s = planned(w, o);
  const double bound = restToRestTimeBound(20.0, 1.0, 1.0);
  std::cout << "straight 20 m: " << s.duration() << " s, bound " << bound << " s, ratio "
            << s.duration() / bound << ", compression " << messageCompression(s) << "\n";
  EXPECT_LE(s.duration(), 1.10 * bound);
  expectWithinLimits(s, o, "straight");
  EXPECT_GE(messageCompression(s), 50.0);
}

/// A rest ramp far shorter than its segment still ends on a timing point: da1_crop6's vehicle 6
/// (30 m straight at v_max 0.6 m/s, a_max 1 m/s²: ramps of 0.18 m, 0.6 % of the segment) was
/// planned at 2.22 × T* when such a ramp was dropped and the segment flew as one smooth bump.
TEST(TimedFit, AShortRestRampOnALongSegmentStillEndsOnAPoint) {
  for (const double length : {12.0, 30.0}) {
    FitOptions o = unitLimits();
    o.v_max_mps = 0.6;
    const std::vector<Vec3> w{Vec3(0, 0, 1), Vec3(length, 0, 1)};
    const BSpline s = planned(w, o);
    const double bound = restToRestTimeBound(length, o.v_max_mps, o.a_max_mps2);
    std::cout << "straight " << length << " m at 0.6 m/s: " << s.duration() << " s, ratio "
              << s.duration() / bound << "\n";
    EXPECT_LE(s.duration(), 1.15 * bound) << length << " m";
    expectWithinLimits(s, o, std::to_string(length) + " m");
    EXPECT_GE(messageCompression(s), 50.0) << length << " m";
  }
}

/// Long straights, whose cruise once bulged in speed and was scaled down (80 m at 0.6 m/s: 1.46 ×
/// T*), fly near the bound.
TEST(TimedFit, LongStraightsFlyNearTheBound) {
  const std::vector<std::pair<double, double>> cases{{0.6, 12.0}, {0.6, 30.0}, {0.6, 80.0},
                                                     {1.0, 20.0}, {1.0, 50.0}, {1.0, 80.0},
                                                     {2.0, 50.0}, {2.0, 80.0}};
  for (const auto& [v, length] : cases) {
    FitOptions o = unitLimits();
    o.v_max_mps = v;
    const std::vector<Vec3> w{Vec3(0, 0, 1), Vec3(length, 0, 1)};
    const BSpline s = planned(w, o);
    const double ratio = s.duration() / restToRestTimeBound(length, v, o.a_max_mps2);
    const std::string what = std::to_string(length) + " m at " + std::to_string(v) + " m/s";
    std::cout << "straight " << what << ": ratio " << ratio << "\n";
    EXPECT_LE(ratio, 1.10) << what;
    expectWithinLimits(s, o, what);
    EXPECT_GE(messageCompression(s), 50.0) << what;
  }
}

/// Every straight flies its S-curve (jerk ramps of a tenth of the acceleration time), within
/// about 1.05 × T* whatever its length against its ramps (issue 12 asks 1.10). Before, straights
/// that were mostly ramps flew 1.10–1.22 × T* (12 m at 1 m/s: 1.13; 20 m at 3 m/s, 0.5 m/s²: 1.22).
TEST(TimedFit, EveryStraightFliesWithinTenPercentOfTheBound) {
  for (const double v : {0.5, 1.0, 2.0, 3.0}) {
    for (const double a : {0.5, 1.0, 2.0}) {
      for (const double length : {0.2, 0.5, 1.0, 2.0, 4.0, 8.0, 12.0, 20.0, 50.0}) {
        FitOptions o;
        o.v_max_mps = v;
        o.a_max_mps2 = a;
        const std::vector<Vec3> w{Vec3(1, 2, 1), Vec3(1, 2, 1) + length * Vec3(0.6, 0.8, 0.0)};
        const BSpline s = planned(w, o);
        const double ratio = s.duration() / restToRestTimeBound(length, v, a);
        const std::string what = std::to_string(length) + " m at " + std::to_string(v) + " m/s, " +
                                 std::to_string(a) + " m/s²";
        EXPECT_LE(ratio, 1.06) << what;
        EXPECT_GE(ratio, 1.0) << what;
        expectWithinLimits(s, o, what);
        EXPECT_LT((s.eval(s.tEnd()) - w.back()).norm(), 1e-9) << what;
      }
    }
  }
}

/// The fit reproduces the S-curve from any points on it that include the timing points (its
/// knots stay among the spline's), and from the two ends alone it still meets the limits.
TEST(TimedFit, AStraightKeepsItsTimingWhenDensifiedAndMeetsTheLimitsFromItsEnds) {
  const FitOptions o = unitLimits();
  const std::vector<Vec3> ends{Vec3(0, 0, 1), Vec3(12, 0, 1)};
  const std::vector<Vec3> timed = withTimingWaypoints(ends, o);
  ASSERT_EQ(timed.size(), 6u);
  std::vector<Vec3> dense = timed;
  dense.insert(dense.begin() + 3, (timed[2] + timed[3]) / 2.0);
  dense.insert(dense.begin() + 1, (timed[0] + timed[1]) / 2.0);
  const auto a = fitTimedSpline(timed, o);
  const auto b = fitTimedSpline(dense, o);
  const auto c = fitTimedSpline(ends, o);
  ASSERT_TRUE(a && b && c);
  EXPECT_NEAR(a->duration(), b->duration(), 1e-6);
  for (int k = 0; k <= 200; ++k) {
    const double t = a->duration() * k / 200;
    EXPECT_LT((a->eval(t) - b->eval(t)).norm(), 1e-6);
  }
  expectWithinLimits(*b, o, "densified");
  expectWithinLimits(*c, o, "two ends");
}

TEST(TimedFit, LAndZigzagPaths) {
  const FitOptions o = unitLimits();
  const std::vector<std::vector<Vec3>> paths{
      {Vec3(0, 0, 1), Vec3(10, 0, 1), Vec3(10, 10, 1)},
      {Vec3(0, 0, 1), Vec3(5, 3, 1), Vec3(10, 0, 1), Vec3(15, 3, 1), Vec3(20, 0, 1)},
      {Vec3(0, 0, 1), Vec3(8, 0, 1), Vec3(8, 1, 1), Vec3(16, 1, 1)},
  };
  // A right angle and a zigzag of 62° turns cost little; a 1 m jog between two right angles
  // (corners ignored by the bound) costs more.
  const std::vector<double> max_ratio{1.2, 1.2, 1.6};
  for (std::size_t k = 0; k < paths.size(); ++k) {
    const std::vector<Vec3>& w = paths[k];
    const BSpline s = planned(w, o);
    const double bound = restToRestTimeBound(pathLength(w), o.v_max_mps, o.a_max_mps2);
    std::cout << w.size() << " waypoints: " << s.duration() << " s, bound " << bound << " s, ratio "
              << s.duration() / bound << ", compression " << messageCompression(s) << "\n";
    EXPECT_LE(s.duration(), max_ratio[k] * bound);
    // The curve passes through every waypoint.
    for (const Vec3& p : w) {
      double closest = 1e9;
      for (int j = 0; j <= 20000; ++j) {
        closest = std::min(closest, (s.eval(s.tBegin() + s.duration() * j / 20000) - p).norm());
      }
      EXPECT_LT(closest, 0.01);
    }
    expectWithinLimits(s, o, "corner path");
    EXPECT_GE(messageCompression(s), 50.0);
  }
}

TEST(TimedFit, ShortPathTriangularProfile) {
  const FitOptions o = unitLimits();
  for (double len : {0.2, 0.5, 1.0}) {
    const std::vector<Vec3> w{Vec3(0, 0, 1), Vec3(len, 0, 1)};
    const BSpline s = planned(w, o);
    const double bound = restToRestTimeBound(len, 1.0, 1.0);
    std::cout << "short " << len << " m: " << s.duration() << " s, bound " << bound << " s, ratio "
              << s.duration() / bound << "\n";
    EXPECT_LE(s.duration(), 1.10 * bound);
    expectWithinLimits(s, o, "short");
  }
}

TEST(TimedFit, RandomPathsMeetTheLimits) {
  SeededRng rng(2024);
  for (int k = 0; k < 30; ++k) {
    FitOptions o;
    o.v_max_mps = rng.uniform(0.5, 3.0);
    o.a_max_mps2 = rng.uniform(0.3, 3.0);
    std::vector<Vec3> w;
    const int n = 2 + k % 8;
    for (int i = 0; i < n; ++i) {
      w.emplace_back(rng.uniform(0, 20), rng.uniform(0, 20), rng.uniform(0, 4));
    }
    const BSpline s = planned(w, o);
    expectWithinLimits(s, o, "random " + std::to_string(k));
    EXPECT_GE(s.duration(), restToRestTimeBound(pathLength(w), o.v_max_mps, o.a_max_mps2) * 0.9);
  }
}

TEST(TimedFit, MovingSplicesMeetTheLimits) {
  SeededRng rng(77);
  const FitOptions o = unitLimits();
  int fitted = 0;
  for (int k = 0; k < 20; ++k) {
    // The vehicle flies along +x at up to v_max; the splice continues through random points.
    const double speed = rng.uniform(0.1, 0.9);
    EndState start;
    start.velocity_mps = Vec3(speed, 0, 0);
    start.acceleration_mps2 = Vec3(0, rng.uniform(-0.3, 0.3), 0);
    std::vector<Vec3> w{Vec3(0, 0, 1)};
    w.emplace_back(3.0, rng.uniform(-1, 1), 1);
    for (int i = 0; i < 1 + k % 4; ++i) {
      w.emplace_back(w.back() + Vec3(rng.uniform(2, 6), rng.uniform(-3, 3), 0));
    }
    std::vector<double> min_durations(w.size() - 1, 0.0);
    if (k % 2 == 1) min_durations[1] = 2.0 * (w[2] - w[1]).norm();  // a slower passage
    const auto s = fitTimedSplineWithDurations(w, min_durations, o, 5.0, start, {});
    if (!s) continue;
    ++fitted;
    EXPECT_LT((s->derivative(5.0, 1) - start.velocity_mps).norm(), 1e-9);
    EXPECT_DOUBLE_EQ(s->tBegin(), 5.0);
    expectWithinLimits(*s, o, "splice " + std::to_string(k));
    // Every interval lasts at least what was asked for.
    const auto& U = s->knots();
    std::vector<double> t{U.front()};
    for (std::size_t i = 5; i + 5 < U.size(); ++i) t.push_back(U[i]);
    t.push_back(U.back());
    for (std::size_t i = 0; i < min_durations.size(); ++i) {
      EXPECT_GE(t[i + 1] - t[i], min_durations[i] - 1e-9);
    }
  }
  EXPECT_GE(fitted, 18);
}

TEST(TimedFit, SpliceTurningAwayFromAFastStartIsRefused) {
  // Near v_max along +x, the route turns straight to +y: slowing the rest down only lengthens
  // the overshoot, so no timing meets the limits. Refused, not stretched without end.
  const FitOptions o = unitLimits();
  EndState start;
  start.velocity_mps = Vec3(0.925, 0, 0);
  start.acceleration_mps2 = Vec3(0.018, 0, 0);
  const std::vector<Vec3> w{{9.03, 6, 3},  {9.03, 10.63, 3}, {14.12, 10.63, 3}, {18.69, 6, 3},
                            {19.72, 6, 3}, {20.73, 6, 3},    {21.76, 6, 3},     {22.78, 6, 3},
                            {23.81, 6, 3}, {24.82, 6, 3},    {25.84, 6, 3},     {26.84, 6, 3},
                            {27.86, 6, 3}, {28, 6, 3}};
  std::optional<BSpline> s;
  EXPECT_NO_THROW(s = fitTimedSplineWithDurations(w, std::vector<double>(w.size() - 1, 0.0), o,
                                                  9.29, start, {}));
  if (s) expectWithinLimits(*s, o, "sharp splice");
}

TEST(TimingWaypoints, StayOnThePolylineAndWithinTheBudget) {
  FitOptions o = unitLimits();
  const std::vector<Vec3> w{Vec3(0, 0, 1), Vec3(30, 0, 1), Vec3(30, 0.5, 1), Vec3(31, 0.5, 1)};
  const std::vector<Vec3> t = withTimingWaypoints(w, o);
  EXPECT_GT(t.size(), w.size());
  EXPECT_NEAR(pathLength(t), pathLength(w), 1e-9);
  EXPECT_LE(t.size(), w.size() + 3 * o.max_timing_waypoints_per_segment);
  // A tight budget adds only the free points.
  o.min_message_compression = 1e6;
  EXPECT_EQ(withTimingWaypoints(w, o).size(), w.size() + o.free_timing_waypoints);
  o.free_timing_waypoints = 0;
  EXPECT_EQ(withTimingWaypoints(w, o).size(), w.size());
}

}  // namespace
}  // namespace swarm::spline
