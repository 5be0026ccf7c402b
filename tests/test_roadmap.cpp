#include <gtest/gtest.h>

#include <algorithm>
#include <stdexcept>
#include <string>
#include <utility>

#include "swarm/core/random.h"
#include "swarm/roadmap/query.h"
#include "swarm/roadmap/roadmap.h"
#include "swarm/roadmap/shorten.h"

namespace swarm::roadmap {
namespace {

struct Fixture {
  Bounds bounds{{0, 0, 0}, {20, 10, 4}};
  env::ClearanceMap map{{env::Box{{9, 0, 0}, {11, 4, 4}}, env::Box{{9, 6, 0}, {11, 10, 4}},
                         env::Sphere{{4, 5, 2}, 1.0}},
                        0.2};
  double d_safe = 0.4;
  RoadmapOptions options;
  Fixture() {
    options.seed = 5;
    options.samples = 800;
    options.k_neighbours = 10;
    options.max_edge_length_m = 4.0;
  }
};

TEST(Roadmap, SameSeedSameDigestAnyThreadCount) {
  Fixture f;
  const Roadmap a = buildRoadmap(f.bounds, f.map, f.d_safe, f.options, 1);
  const Roadmap b = buildRoadmap(f.bounds, f.map, f.d_safe, f.options, 2);
  EXPECT_EQ(a.digest(), b.digest());
  EXPECT_EQ(a.nodes.size(), 800u);
  EXPECT_EQ(a.edges, b.edges);
  f.options.seed = 6;
  EXPECT_NE(buildRoadmap(f.bounds, f.map, f.d_safe, f.options).digest(), a.digest());
}

TEST(Roadmap, NodesAndEdgesAreFreeAndShort) {
  Fixture f;
  const Roadmap rm = buildRoadmap(f.bounds, f.map, f.d_safe, f.options);
  for (const Vec3& n : rm.nodes) {
    EXPECT_TRUE(f.bounds.contains(n));
    EXPECT_GE(f.map.clearance(n), f.d_safe);
  }
  for (const auto& [a, b] : rm.edges) {
    EXPECT_LT(a, b);
    EXPECT_LE((rm.nodes[a] - rm.nodes[b]).norm(), f.options.max_edge_length_m);
    for (int k = 0; k <= 200; ++k) {
      EXPECT_GE(f.map.clearance(rm.nodes[a] + (rm.nodes[b] - rm.nodes[a]) * (k / 200.0)), f.d_safe);
    }
  }
  EXPECT_GT(rm.edges.size(), rm.nodes.size());
}

TEST(NodeIndex, NearestMatchesLinearScan) {
  SeededRng rng(8);
  std::vector<Vec3> nodes;
  for (int i = 0; i < 3000; ++i)
    nodes.emplace_back(rng.uniform(0, 5), rng.uniform(0, 5), rng.uniform(0, 5));
  const NodeIndex index(nodes);
  for (int q = 0; q < 200; ++q) {
    const Vec3 p(rng.uniform(0, 5), rng.uniform(0, 5), rng.uniform(0, 5));
    std::vector<std::uint32_t> order(nodes.size());
    for (std::uint32_t i = 0; i < order.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](auto a, auto b) {
      const double da = (nodes[a] - p).squaredNorm(), db = (nodes[b] - p).squaredNorm();
      return da != db ? da < db : a < b;
    });
    order.resize(12);
    EXPECT_EQ(index.nearest(p, 12), order);
  }
}

TEST(Roadmap, RemoveBlockedDropsExactlyTheBlockedEdges) {
  Fixture f;
  Roadmap rm = buildRoadmap(f.bounds, f.map, f.d_safe, f.options);
  Roadmap copy = rm;
  env::ClearanceMap grown({env::Box{{9, 0, 0}, {11, 4, 4}}, env::Box{{9, 6, 0}, {11, 10, 4}},
                           env::Sphere{{4, 5, 2}, 1.0}, env::Sphere{{15, 5, 2}, 1.5}},
                          0.2);
  const std::size_t removed = rm.removeBlocked(grown, f.d_safe);
  copy.removeBlocked(grown, f.d_safe);
  EXPECT_EQ(rm.digest(), copy.digest());
  EXPECT_GT(removed, 0u);
  for (const auto& [a, b] : rm.edges)
    EXPECT_TRUE(grown.segmentFree(rm.nodes[a], rm.nodes[b], f.d_safe));
}

/// Oracle shortest path: Bellman-Ford over the same graph with the same start/goal links.
double bellmanFord(const Roadmap& rm, const std::vector<std::pair<std::uint32_t, double>>& src,
                   const std::vector<std::pair<std::uint32_t, double>>& dst) {
  std::vector<double> d(rm.nodes.size(), 1e18);
  for (auto [n, c] : src) d[n] = std::min(d[n], c);
  for (std::size_t it = 0; it < rm.nodes.size(); ++it) {
    bool changed = false;
    for (const auto& [a, b] : rm.edges) {
      const double l = (rm.nodes[a] - rm.nodes[b]).norm();
      if (d[a] + l < d[b]) d[b] = d[a] + l, changed = true;
      if (d[b] + l < d[a]) d[a] = d[b] + l, changed = true;
    }
    if (!changed) break;
  }
  double best = 1e18;
  for (auto [n, c] : dst) best = std::min(best, d[n] + c);
  return best;
}

double pathLength(const std::vector<Vec3>& w) {
  double l = 0;
  for (std::size_t i = 1; i < w.size(); ++i) l += (w[i] - w[i - 1]).norm();
  return l;
}

TEST(Query, DijkstraIsOptimalAgainstBellmanFord) {
  Fixture f;
  const Roadmap rm = buildRoadmap(f.bounds, f.map, f.d_safe, f.options);
  const NodeIndex index(rm.nodes);
  const Vec3 start(1, 2, 2), goal(19, 1, 2);  // the wall hides them from each other
  const QueryResult q = queryPath(rm, index, f.map, f.d_safe, start, goal);
  ASSERT_EQ(q.status, PlanStatus::kOk);
  std::vector<std::pair<std::uint32_t, double>> src, dst;
  for (auto n : index.nearest(start, 16)) {
    if (f.map.segmentFree(start, rm.nodes[n], f.d_safe))
      src.emplace_back(n, (rm.nodes[n] - start).norm());
  }
  for (auto n : index.nearest(goal, 16)) {
    if (f.map.segmentFree(goal, rm.nodes[n], f.d_safe))
      dst.emplace_back(n, (rm.nodes[n] - goal).norm());
  }
  EXPECT_NEAR(pathLength(q.waypoints), bellmanFord(rm, src, dst), 1e-9);
  for (std::size_t i = 1; i < q.waypoints.size(); ++i) {
    EXPECT_TRUE(f.map.segmentFree(q.waypoints[i - 1], q.waypoints[i], f.d_safe));
  }
  const auto short_path = shortenPath(q.waypoints, f.map, f.d_safe);
  EXPECT_LE(short_path.size(), q.waypoints.size());
  EXPECT_LE(pathLength(short_path), pathLength(q.waypoints) + 1e-9);
  EXPECT_EQ(short_path.front(), start);
  EXPECT_EQ(short_path.back(), goal);
  for (std::size_t i = 1; i < short_path.size(); ++i) {
    EXPECT_TRUE(f.map.segmentFree(short_path[i - 1], short_path[i], f.d_safe));
  }
}

TEST(Query, StatusValuesForImpossibleQueries) {
  Fixture f;
  const Roadmap rm = buildRoadmap(f.bounds, f.map, f.d_safe, f.options);
  const NodeIndex index(rm.nodes);
  EXPECT_EQ(queryPath(rm, index, f.map, f.d_safe, {10, 2, 2}, {19, 8, 2}).status,
            PlanStatus::kStartInCollision);
  EXPECT_EQ(queryPath(rm, index, f.map, f.d_safe, {1, 2, 2}, {4, 5, 2.5}).status,
            PlanStatus::kGoalInCollision);
  // A sealed room around the goal: free goal, no roadmap node visible from it.
  env::ClearanceMap sealed({env::Box{{9, 0, 0}, {11, 4, 4}}, env::Box{{9, 6, 0}, {11, 10, 4}},
                            env::Box{{16, 6, 0}, {20, 6.2, 4}}, env::Box{{16, 9.8, 0}, {20, 10, 4}},
                            env::Box{{15.8, 6, 0}, {16, 10, 4}}},
                           0.2);
  Roadmap rm2 = rm;
  rm2.removeBlocked(sealed, f.d_safe);
  const QueryResult q = queryPath(rm2, index, sealed, f.d_safe, {1, 2, 2}, {18, 8, 2});
  EXPECT_TRUE(q.status == PlanStatus::kNoPath || q.status == PlanStatus::kGoalNotConnectable)
      << toString(q.status);
  // Start sealed in a small hollow cube: free itself, but no node and no way out.
  const Vec3 c(1.5, 2, 2);
  const double in = 0.6, out = 0.8;
  std::vector<env::Shape> slabs;
  for (int axis = 0; axis < 3; ++axis) {
    for (int side : {-1, 1}) {
      Vec3 lo = c - Vec3::Constant(out), hi = c + Vec3::Constant(out);
      (side < 0 ? hi : lo)[axis] = c[axis] + side * in;
      slabs.push_back(env::Box{lo, hi});
    }
  }
  const env::ClearanceMap shell(slabs, 0.2);
  Roadmap rm3 = rm;
  rm3.removeBlocked(shell, f.d_safe);
  EXPECT_EQ(queryPath(rm3, index, shell, f.d_safe, c, {19, 8, 2}).status,
            PlanStatus::kStartNotConnectable);
}

TEST(KeepOut, SegmentDistanceIsExact) {
  const std::vector<KeepOut> k = {{Vec3(5, 1, 0), 1.0}};
  EXPECT_TRUE(entersKeepOut({0, 0, 0}, {10, 0, 0}, KeepOut{Vec3(5, 0.99, 0), 1.0}));
  EXPECT_FALSE(entersKeepOut({0, 0, 0}, {10, 0, 0}, k));  // exactly 1 m away: not inside
  EXPECT_FALSE(entersKeepOut({0, 0, 0}, {3, 0, 0}, KeepOut{Vec3(4.5, 0, 0), 1.0}));
  EXPECT_TRUE(entersKeepOut({0, 0, 0}, {3.6, 0, 0}, KeepOut{Vec3(4.5, 0, 0), 1.0}));
  EXPECT_FALSE(entersKeepOut({0, 0, 0}, {10, 0, 0}, std::vector<KeepOut>{}));
  EXPECT_TRUE(entersKeepOut({0, 0, 0}, {10, 0, 0}, {k.front(), KeepOut{Vec3(5, 0.5, 0), 1.0}}))
      << "any of them";
}

TEST(KeepOut, TheNearestPointOfASegmentIsClampedToItsEnds) {
  EXPECT_TRUE(closestOnSegment({0, 0, 0}, {10, 0, 0}, {4, 3, 0}).isApprox(Vec3(4, 0, 0)));
  EXPECT_TRUE(closestOnSegment({0, 0, 0}, {10, 0, 0}, {-2, 1, 0}).isApprox(Vec3(0, 0, 0)));
  EXPECT_TRUE(closestOnSegment({0, 0, 0}, {10, 0, 0}, {12, -1, 5}).isApprox(Vec3(10, 0, 0)));
  EXPECT_TRUE(closestOnSegment({1, 1, 1}, {1, 1, 1}, {5, 5, 5}).isApprox(Vec3(1, 1, 1)));
}

TEST(KeepOut, ASegmentMayLeaveTheRegionItStartsInButNotGoDeeper) {
  const std::vector<KeepOut> k = {{Vec3(0, 0, 0), 2.0}};
  EXPECT_FALSE(entersKeepOut({1, 0, 0}, {5, 0, 0}, k));   // straight out
  EXPECT_FALSE(entersKeepOut({1, 0, 0}, {1, 5, 0}, k));   // out sideways: never nearer than 1 m
  EXPECT_TRUE(entersKeepOut({1, 0, 0}, {-5, 0, 0}, k));   // through the centre
  EXPECT_TRUE(entersKeepOut({1, 0, 0}, {0.5, 3, 0}, k));  // nearer first, then out
  // Starting outside, the radius binds as before.
  EXPECT_TRUE(entersKeepOut({3, -3, 0}, {3, 3, 0}, KeepOut{Vec3(1.5, 0, 0), 2.0}));
}

TEST(KeepOut, AQueryFromInsideARegionLeavesIt) {
  Fixture f;
  const Roadmap rm = buildRoadmap(f.bounds, f.map, f.d_safe, f.options);
  const NodeIndex index(rm.nodes);
  const Vec3 start(15, 5, 2), goal(1, 8.5, 2);
  // The start stands in a region (a path kept out of before launch, where the vehicle stopped
  // to make way): every way out starts inside it, and the query takes one that leaves it.
  QueryOptions o;
  o.keep_out = {{Vec3(15.5, 5, 2), 1.5}};
  const QueryResult out = queryPath(rm, index, f.map, f.d_safe, start, goal, o);
  ASSERT_EQ(out.status, PlanStatus::kOk) << toString(out.status);
  const KeepOut& region = o.keep_out.front();
  double nearest = (start - region.centre_m).norm();
  for (std::size_t i = 1; i < out.waypoints.size(); ++i) {
    EXPECT_FALSE(entersKeepOut(out.waypoints[i - 1], out.waypoints[i], o.keep_out)) << i;
    for (double t = 0.0; t <= 1.0; t += 0.01) {
      const Vec3 p = out.waypoints[i - 1] + t * (out.waypoints[i] - out.waypoints[i - 1]);
      nearest = std::min(nearest, (p - region.centre_m).norm());
    }
  }
  EXPECT_GE(nearest, (start - region.centre_m).norm() - 1e-9);
}

TEST(KeepOut, QueryGoesAroundAndKeepsTheRoadmap) {
  Fixture f;
  const Roadmap rm = buildRoadmap(f.bounds, f.map, f.d_safe, f.options);
  const NodeIndex index(rm.nodes);
  const Vec3 start(1, 8.5, 2), goal(19, 5, 2);
  const QueryResult direct = queryPath(rm, index, f.map, f.d_safe, start, goal);
  ASSERT_EQ(direct.status, PlanStatus::kOk);
  // Something stands still in the gap of the wall (x 9..11, y 4..6): the query must find
  // another way or none; here the gap is the only way, so none.
  QueryOptions o;
  o.keep_out = {{Vec3(10, 5, 2), 2.5}};
  const QueryResult blocked = queryPath(rm, index, f.map, f.d_safe, start, goal, o);
  EXPECT_EQ(blocked.status, PlanStatus::kNoPath);
  // A keep-out on the direct way in the open half: the path goes around it, every segment and
  // the shortened path stay out, and the roadmap is untouched (same digest).
  o.keep_out = {{Vec3(15, 5, 2), 1.0}};
  const std::string digest = rm.digest();
  const QueryResult around = queryPath(rm, index, f.map, f.d_safe, start, goal, o);
  ASSERT_EQ(around.status, PlanStatus::kOk) << toString(around.status);
  for (std::size_t i = 1; i < around.waypoints.size(); ++i) {
    EXPECT_FALSE(entersKeepOut(around.waypoints[i - 1], around.waypoints[i], o.keep_out));
  }
  const std::vector<Vec3> shortened = shortenPath(around.waypoints, f.map, f.d_safe, o.keep_out);
  for (std::size_t i = 1; i < shortened.size(); ++i) {
    EXPECT_FALSE(entersKeepOut(shortened[i - 1], shortened[i], o.keep_out));
    EXPECT_TRUE(f.map.segmentFree(shortened[i - 1], shortened[i], f.d_safe));
  }
  EXPECT_EQ(rm.digest(), digest);
}

/// Distance from p to the segment a–b.
double distanceToSegment(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 d = b - a;
  const double t = std::clamp((p - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
  return (a + t * d - p).norm();
}

TEST(Shorten, HandMadePathFollowsAlgorithm311) {
  // A zigzag past a disc of radius 0.3 at (3, 0.2): from w0 the segments to w2 and w3 are free,
  // the one to w4 grazes the disc, so w3 is kept and becomes the current waypoint; from w3 the
  // segments to w5 and w6 are free. Result w0, w3, w6, after exactly the five checks the prose
  // reading makes (current, after-next), in that order.
  const std::vector<Vec3> w{{0, 0, 0}, {1, 1, 0}, {2, 0, 0}, {3, 1, 0},
                            {4, 0, 0}, {5, 1, 0}, {6, 0, 0}};
  const Vec3 disc(3, 0.2, 0);
  std::vector<std::pair<Vec3, Vec3>> calls;
  const auto free = [&](const Vec3& a, const Vec3& b) {
    calls.emplace_back(a, b);
    return distanceToSegment(disc, a, b) > 0.3;
  };
  const std::vector<Vec3> out = shortenWaypoints(w, free);
  EXPECT_EQ(out, (std::vector<Vec3>{w[0], w[3], w[6]}));
  const std::vector<std::pair<Vec3, Vec3>> expected{
      {w[0], w[2]}, {w[0], w[3]}, {w[0], w[4]}, {w[3], w[5]}, {w[3], w[6]}};
  EXPECT_EQ(calls, expected);
}

TEST(Shorten, StopsAtTheFirstBlockedSegmentNotTheFarthestVisible) {
  // w0–w2 is blocked but w0–w3 is free: Alg. 3.1.1 keeps w1 (the next waypoint stays when the
  // segment past it is blocked); a farthest-visible jump (TDC-JPS §3.3) would go w0–w3.
  const std::vector<Vec3> w{{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}};
  const auto free = [&](const Vec3& a, const Vec3& b) { return !(a == w[0] && b == w[2]); };
  EXPECT_EQ(shortenWaypoints(w, free), (std::vector<Vec3>{w[0], w[1], w[3]}));
}

TEST(Shorten, ThesisRuleRunsOnlyOnMoreThanFiveSegments) {
  const auto always = [](const Vec3&, const Vec3&) { return true; };
  std::vector<Vec3> five;
  for (int i = 0; i <= 5; ++i) five.emplace_back(i, i % 2, 0);
  std::vector<Vec3> six = five;
  six.emplace_back(6, 0, 0);
  ShortenOptions thesis;
  thesis.min_segments = kThesisMinSegments;
  EXPECT_EQ(shortenWaypoints(five, always, thesis), five);  // 5 segments: unchanged
  EXPECT_EQ(shortenWaypoints(six, always, thesis), (std::vector<Vec3>{six.front(), six.back()}));
  // The default (0) always runs, as the runtime did before the option existed.
  EXPECT_EQ(shortenWaypoints(five, always), (std::vector<Vec3>{five.front(), five.back()}));
  // Two points or fewer come back as they are.
  EXPECT_EQ(shortenWaypoints(std::vector<Vec3>{}, always), std::vector<Vec3>{});
  EXPECT_EQ(shortenWaypoints(std::vector<Vec3>{five[0], five[1]}, always),
            (std::vector<Vec3>{five[0], five[1]}));
}

TEST(Shorten, NegativeMinSegmentsIsMisuse) {
  ShortenOptions o;
  o.min_segments = -1;
  try {
    o.validate();
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("min_segments"), std::string::npos);
  }
}

TEST(Shorten, ClearanceMapPathHonoursTheThesisRule) {
  // The roadmap's predicate through shortenPath's trailing options: a 5-segment path through
  // the open half stays as it is under the thesis rule, and shortens to its ends without it.
  Fixture f;
  std::vector<Vec3> w;
  for (int i = 0; i <= 5; ++i) w.emplace_back(12.0 + i, 5.0 + 0.5 * (i % 2), 2.0);
  ShortenOptions thesis;
  thesis.min_segments = kThesisMinSegments;
  EXPECT_EQ(shortenPath(w, f.map, f.d_safe, {}, thesis), w);
  EXPECT_EQ(shortenPath(w, f.map, f.d_safe), (std::vector<Vec3>{w.front(), w.back()}));
}

}  // namespace
}  // namespace swarm::roadmap
