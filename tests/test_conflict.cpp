#include <gtest/gtest.h>

#include <cmath>

#include "swarm/conflict/conflict.h"
#include "swarm/core/random.h"
#include "swarm/spline/trajectory_fit.h"

namespace swarm::conflict {
namespace {

spline::BSpline line(const Vec3& a, const Vec3& b, double v_max = 1.0) {
  spline::FitOptions o;
  o.v_max_mps = v_max;
  o.a_max_mps2 = 1.0;
  return *spline::fitTimedSpline({a, b}, o);
}

double denseMin(const TimedCurve& a, const TimedCurve& b, double dt) {
  double best = 1e18;
  const double t0 = std::min(a.start_sim_s, b.start_sim_s);
  const double t1 = std::max(a.endTime(), b.endTime());
  for (double t = t0; t <= t1; t += dt)
    best = std::min(best, (a.positionAt(t) - b.positionAt(t)).norm());
  return best;
}

TEST(Conflict, ParallelNearMissAndNearHit) {
  const auto a = line({0, 0, 2}, {10, 0, 2});
  const auto b_miss = line({0, 1.01, 2}, {10, 1.01, 2});
  const auto b_hit = line({0, 0.99, 2}, {10, 0.99, 2});
  const auto r_miss = checkSeparation(makeTimedCurve(a, 0), makeTimedCurve(b_miss, 0), 1.0);
  const auto r_hit = checkSeparation(makeTimedCurve(a, 0), makeTimedCurve(b_hit, 0), 1.0);
  EXPECT_FALSE(r_miss.inConflict());
  EXPECT_NEAR(r_miss.min_separation_m, 1.01, 1e-9);
  ASSERT_TRUE(r_hit.inConflict());
  EXPECT_NEAR(*r_hit.t_conflict_s, 0.0, 1e-12);
}

TEST(Conflict, ExactlyTheSeparationMeetsItDespiteRounding) {
  // forest_crossing12: a goal 1 m below another vehicle's start, read 0.9999999999999996 m.
  EXPECT_FALSE(undercuts(0.9999999999999996, 1.0));
  EXPECT_FALSE(undercuts(1.0, 1.0));
  EXPECT_TRUE(undercuts(1.0 - 1e-6, 1.0));
  const Vec3 goal(38, 17.4, 2.5);
  const spline::BSpline parked = spline::BSpline::constant(goal + Vec3(0, 0, 1.0));
  const auto arriving = line({30, 17.4, 2.5}, goal);
  const auto r = checkSeparation(makeTimedCurve(arriving, 0), makeTimedCurve(parked, 0), 1.0);
  EXPECT_FALSE(r.inConflict());
  EXPECT_NEAR(r.min_separation_m, 1.0, 1e-12);
  const spline::BSpline closer = spline::BSpline::constant(goal + Vec3(0, 0, 0.999));
  EXPECT_TRUE(
      checkSeparation(makeTimedCurve(arriving, 0), makeTimedCurve(closer, 0), 1.0).inConflict());
}

TEST(Conflict, CrossingFoundAtTheRightTimeAndPlace) {
  const auto a = line({0, 5, 2}, {10, 5, 2});
  const auto b = line({5, 0, 2}, {5, 10, 2});
  const auto r = checkSeparation(makeTimedCurve(a, 0), makeTimedCurve(b, 0), 1.0);
  ASSERT_TRUE(r.inConflict());
  EXPECT_LT(r.min_separation_m, 0.05);
  EXPECT_LT((r.p_conflict_a - r.p_conflict_b).norm(), 1.0);
  // Delaying b by its whole duration removes the conflict: a is long past the crossing.
  const auto r2 = checkSeparation(makeTimedCurve(a, 0), makeTimedCurve(b, b.duration() + 1), 1.0);
  EXPECT_FALSE(r2.inConflict());
}

TEST(Conflict, ShortDipBetweenCoarseSamplesIsNotMissed) {
  // Head-on at full speed: the separation is below 1 m for under a second.
  const auto a = line({0, 0, 2}, {40, 0, 2}, 4.0);
  const auto b = line({40, 0.8, 2}, {0, 0.8, 2}, 4.0);
  const auto ta = makeTimedCurve(a, 0), tb = makeTimedCurve(b, 0);
  const auto r = checkSeparation(ta, tb, 1.0);
  ASSERT_TRUE(r.inConflict());
  EXPECT_NEAR(r.min_separation_m, denseMin(ta, tb, 1e-4), 0.05);
  // A sampler stepping 2 s could step right over it; the bound-driven step does not.
}

TEST(Conflict, RandomPairsAgreeWithDenseOracle) {
  SeededRng rng(12);
  int conflicts = 0;
  for (int i = 0; i < 60; ++i) {
    auto rnd = [&] { return Vec3(rng.uniform(0, 10), rng.uniform(0, 10), 2.0); };
    const auto a = *spline::fitTimedSpline({rnd(), rnd(), rnd()}, {});
    const auto b = *spline::fitTimedSpline({rnd(), rnd(), rnd()}, {});
    const auto ta = makeTimedCurve(a, 0), tb = makeTimedCurve(b, rng.uniform(0, 5));
    const auto r = checkSeparation(ta, tb, 1.0);
    const double oracle = denseMin(ta, tb, 1e-3);
    EXPECT_NEAR(r.min_separation_m, oracle, 0.051);
    if (oracle < 1.0 - 1e-3) {
      EXPECT_TRUE(r.inConflict());
    }
    if (oracle > 1.0 + 1e-3) {
      EXPECT_FALSE(r.inConflict());
    }
    // Asked for the first conflict only, the check steps by the requirement alone and stops
    // there: the same verdict, at the same first time to within its step.
    CheckOptions first_only;
    first_only.first_conflict_only = true;
    const auto f = checkSeparation(ta, tb, 1.0, first_only);
    EXPECT_EQ(f.inConflict(), r.inConflict());
    if (f.inConflict() && r.inConflict()) {
      EXPECT_NEAR(*f.t_conflict_s, *r.t_conflict_s, 0.01);
      EXPECT_LT((f.p_conflict_a - f.p_conflict_b).norm(), 1.0);
    }
    conflicts += r.inConflict();
  }
  EXPECT_GT(conflicts, 5);
}

TEST(Conflict, HoldsBeforeStartAndAfterEnd) {
  // b parks on a's path long after finishing; a comes by later and must see it.
  const auto a = line({0, 0, 2}, {10, 0, 2});
  const auto b = line({5, 5, 2}, {5, 0.5, 2});
  const auto r = checkSeparation(makeTimedCurve(a, 100), makeTimedCurve(b, 0), 1.0);
  ASSERT_TRUE(r.inConflict());
  EXPECT_GT(*r.t_conflict_s, 100.0);
}

TEST(Conflict, AnEmptyWindowChecksNothing) {
  const auto a = line({0, 0, 2}, {10, 0, 2});
  const TimedCurve ta = makeTimedCurve(a, 0), tb = makeTimedCurve(a, 0);
  ASSERT_TRUE(checkSeparation(ta, tb, 1.0).inConflict());
  CheckOptions empty;
  empty.from_sim_s = 10.0;
  empty.until_sim_s = 5.0;
  const SeparationReport r = checkSeparation(ta, tb, 1.0, empty);
  EXPECT_FALSE(r.inConflict());
  EXPECT_TRUE(std::isinf(r.min_separation_m));
  // A window of one instant is still checked.
  empty.until_sim_s = 10.0;
  EXPECT_TRUE(checkSeparation(ta, tb, 1.0, empty).inConflict());
}

/// Every piece holds its part of the curve (position in the box, speed within the bound), and
/// the pieces follow each other without gap from −∞ to +∞.
TEST(Conflict, SpacetimeBoxesHoldTheCurve) {
  SeededRng rng(5);
  for (int n = 0; n < 20; ++n) {
    auto rnd = [&] { return Vec3(rng.uniform(0, 10), rng.uniform(0, 10), rng.uniform(0, 3)); };
    const auto c = *spline::fitTimedSpline({rnd(), rnd(), rnd(), rnd()}, {});
    const TimedCurve tc = makeTimedCurve(c, rng.uniform(-5, 5));
    const std::vector<SpacetimeBox> boxes = spacetimeBoxes(tc);
    ASSERT_GE(boxes.size(), 3u);
    EXPECT_TRUE(std::isinf(boxes.front().t0_sim_s) && boxes.front().t0_sim_s < 0);
    EXPECT_TRUE(std::isinf(boxes.back().t1_sim_s) && boxes.back().t1_sim_s > 0);
    const spline::BSpline vel = c.derivativeCurve();
    for (std::size_t i = 0; i < boxes.size(); ++i) {
      const SpacetimeBox& b = boxes[i];
      if (i > 0) {
        EXPECT_EQ(b.t0_sim_s, boxes[i - 1].t1_sim_s);
      }
      const double from = std::max(b.t0_sim_s, tc.beginTime() - 2.0);
      const double to = std::min(b.t1_sim_s, tc.endTime() + 2.0);
      for (double t = from; t <= to; t += 0.01) {
        const Vec3 p = tc.positionAt(t);
        EXPECT_TRUE((p.array() >= b.box.lo.array() - 1e-9).all() &&
                    (p.array() <= b.box.hi.array() + 1e-9).all())
            << "piece " << i << " at " << t;
        const double u = t - tc.start_sim_s;
        const double speed = u > c.tBegin() && u < c.tEnd() ? vel.eval(u).norm() : 0.0;
        EXPECT_LE(speed, b.speed_bound_mps + 1e-9) << "piece " << i << " at " << t;
      }
    }
  }
}

/// Two vehicles hover 1.02 m apart (required 1 m) for ten minutes; then one drifts 5 cm
/// closer for a moment. The steps there are bounded by the pieces' speed (zero while both
/// hover), and the short dip is still found, at its time.
TEST(Conflict, ALongCloseHoverAndALateDip) {
  const Vec3 p(0, 0, 2), q(1.02, 0, 2), dip(0.97, 0, 2);
  const spline::BSpline hover_a = spline::BSpline::constant(p, 0.0, 600.0);
  // b hovers, then at t = 600 s moves to the dip and back within 2 s (a linear spline).
  const spline::BSpline b(1, {q, q, dip, q}, {0.0, 0.0, 600.0, 601.0, 602.0, 602.0});
  const TimedCurve ta = makeTimedCurve(hover_a, 0.0), tb = makeTimedCurve(b, 0.0);
  const SeparationReport r = checkSeparation(ta, tb, 1.0);
  ASSERT_TRUE(r.inConflict());
  EXPECT_NEAR(*r.t_conflict_s, 600.4, 0.05);
  EXPECT_NEAR(r.min_separation_m, 0.97, 0.05);
  CheckOptions first_only;
  first_only.first_conflict_only = true;
  const SeparationReport f = checkSeparation(ta, tb, 1.0, first_only);
  ASSERT_TRUE(f.inConflict());
  EXPECT_NEAR(*f.t_conflict_s, 600.4, 0.05);
  // Apart by more than the requirement everywhere: no conflict, and the minimum is 1.02 m.
  const spline::BSpline shallow(1, {q, q, Vec3(1.01, 0, 2), q},
                                {0.0, 0.0, 600.0, 601.0, 602.0, 602.0});
  const SeparationReport none = checkSeparation(ta, makeTimedCurve(shallow, 0.0), 1.0);
  EXPECT_FALSE(none.inConflict());
  EXPECT_NEAR(none.min_separation_m, 1.01, 0.05);
}

}  // namespace
}  // namespace swarm::conflict
