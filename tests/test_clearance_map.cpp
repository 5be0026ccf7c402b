#include <gtest/gtest.h>

#include <cmath>

#include "swarm/core/random.h"
#include "swarm/env/clearance_map.h"
#include "swarm/env/safety.h"

namespace swarm::env {
namespace {

std::vector<Shape> someShapes() {
  return {Box{{2, 2, 0}, {4, 5, 3}}, Sphere{{7, 7, 2}, 1.2}, Cylinder{{3, 8, 0}, 0.8, 4.0},
          PointCloud{{{8, 2, 1}, {8.1, 2, 1}, {8.2, 2.1, 1.1}}}};
}

TEST(Safety, DistanceFormulaOfTdcJps) {
  VehicleLimits l{0.4, 2.0, 4.0, 0.25};
  EXPECT_NEAR(vehicleRadius(l), std::sqrt(3.0) * 0.2, 1e-12);
  EXPECT_NEAR(safetyDistance(l), std::sqrt(3.0) * 0.2 + 4.0 / 8.0 + 0.5, 1e-12);
}

TEST(ClearanceMap, KdTreeMatchesLinearScan) {
  const ClearanceMap map(someShapes(), 0.25);
  SeededRng rng(1);
  for (int i = 0; i < 2000; ++i) {
    const Vec3 p(rng.uniform(0, 10), rng.uniform(0, 10), rng.uniform(0, 4));
    bool inside = false;
    for (const Shape& s : map.shapes()) {
      if (!std::holds_alternative<PointCloud>(s) && signedDistance(s, p) < 0) inside = true;
    }
    if (inside) {
      EXPECT_LT(map.clearance(p), 0.0);
      continue;
    }
    double best = 1e18;
    for (const Vec3& q : map.points()) best = std::min(best, (p - q).norm());
    EXPECT_NEAR(map.clearance(p), best - map.samplingMargin(), 1e-12);
  }
}

TEST(ClearanceMap, ClearanceNeverOverestimatesTrueDistance) {
  const ClearanceMap map(someShapes(), 0.25);
  SeededRng rng(2);
  for (int i = 0; i < 2000; ++i) {
    const Vec3 p(rng.uniform(0, 10), rng.uniform(0, 10), rng.uniform(0, 4));
    double truth = 1e18;
    for (const Shape& s : map.shapes()) truth = std::min(truth, signedDistance(s, p));
    EXPECT_LE(map.clearance(p), truth + 1e-9);
  }
}

TEST(ClearanceMap, SegmentCheckAgreesWithDenseSampling) {
  const ClearanceMap map(someShapes(), 0.25);
  SeededRng rng(3);
  const double d_safe = 0.5;
  int blocked = 0;
  for (int i = 0; i < 400; ++i) {
    const Vec3 a(rng.uniform(0, 10), rng.uniform(0, 10), rng.uniform(0, 4));
    const Vec3 b(rng.uniform(0, 10), rng.uniform(0, 10), rng.uniform(0, 4));
    double min_c = 1e18;
    for (int k = 0; k <= 4000; ++k)
      min_c = std::min(min_c, map.clearance(a + (b - a) * (k / 4000.0)));
    const bool free = map.segmentFree(a, b, d_safe);
    blocked += !free;
    if (free) EXPECT_GE(min_c, d_safe) << "segment declared free passes closer than d_safe";
    if (min_c >= d_safe + 2 * ClearanceMap::kSegmentTolerance) EXPECT_TRUE(free);
  }
  EXPECT_GT(blocked, 50);
  EXPECT_LT(blocked, 390);
}

TEST(ClearanceMap, EmptyMapIsFreeEverywhere) {
  const ClearanceMap map({}, 0.2);
  EXPECT_TRUE(std::isinf(map.clearance(Vec3::Zero())));
  EXPECT_TRUE(map.segmentFree(Vec3::Zero(), Vec3(10, 0, 0), 1.0));
}

}  // namespace
}  // namespace swarm::env

namespace swarm::env {
namespace {

TEST(ClearanceMapMove, AMovedMapStillAnswers) {
  ClearanceMap a({Sphere{Vec3(0, 0, 0), 1.0}}, 0.1);
  const double before = a.clearance(Vec3(3, 0, 0));
  ClearanceMap b = std::move(a);
  EXPECT_DOUBLE_EQ(b.clearance(Vec3(3, 0, 0)), before);
  ClearanceMap c({Box{Vec3(10, 10, 10), Vec3(11, 11, 11)}}, 0.1);
  c = ClearanceMap({Sphere{Vec3(0, 0, 0), 1.0}}, 0.1);
  EXPECT_DOUBLE_EQ(c.clearance(Vec3(3, 0, 0)), before);
}

}  // namespace
}  // namespace swarm::env
