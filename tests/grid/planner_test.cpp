#include "swarm/grid/planner.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "grid_test_util.h"
#include "swarm/core/constants.h"
#include "swarm/grid/distance_field.h"
#include "swarm/grid/dwa.h"
#include "swarm/grid/path_utils.h"

namespace swarm::grid {
namespace {

/// A 20×20×6 m world with two box obstacles and a wall with a gap.
struct World {
  Bounds bounds;
  std::vector<env::Shape> shapes;
  double d_safe = 0.4;
  OccupancyGrid grid;
  World() {
    bounds.min_m = Vec3(0, 0, 0);
    bounds.max_m = Vec3(20, 20, 6);
    shapes.push_back(env::Box{Vec3(6, 0, 0), Vec3(7, 14, 6)});
    shapes.push_back(env::Box{Vec3(12, 6, 0), Vec3(13, 20, 6)});
    shapes.push_back(env::Sphere{Vec3(16, 3, 3), 1.5});
    grid = OccupancyGrid::fromShapes(bounds, shapes, 0.5, d_safe);
  }
  /// Smallest signed distance to any shape along the polyline (sampled every 2 cm).
  double minDistance(const std::vector<Vec3>& path) const {
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i + 1 < path.size(); ++i) {
      const Vec3 d = path[i + 1] - path[i];
      const int n = std::max(1, static_cast<int>(std::ceil(d.norm() / 0.02)));
      for (int k = 0; k <= n; ++k) {
        for (const auto& s : shapes) {
          best = std::min(best, env::signedDistance(s, path[i] + d * (1.0 * k / n)));
        }
      }
    }
    return best;
  }
};

TEST(PlanOnGrid, EveryPlannerReachesTheGoalKeepingTheSafetyDistance) {
  const World w;
  const Vec3 start(2, 2, 3), goal(18, 18, 3);
  GridPlannerOptions options;
  options.mcts.iterations_per_step = 100;
  for (const config::PlannerKind planner : gridPlanners()) {
    const GridPlanResult r = planOnGrid(planner, w.grid, start, goal, options);
    ASSERT_EQ(r.status, PlanStatus::kOk) << config::toString(planner);
    ASSERT_GE(r.waypoints.size(), 2u) << config::toString(planner);
    EXPECT_EQ(r.waypoints.front(), start) << config::toString(planner);
    EXPECT_EQ(r.waypoints.back(), goal) << config::toString(planner);
    EXPECT_GT(r.stats.nodes_expanded, 0u) << config::toString(planner);
    EXPECT_GE(w.minDistance(r.waypoints), w.d_safe) << config::toString(planner);
    EXPECT_EQ(r.stats.time_ms, 0.0) << config::toString(planner);
  }
}

TEST(PlanOnGrid, GridPlannersAreTheKnownPlannersButPrm) {
  std::vector<config::PlannerKind> expected;
  for (config::PlannerKind p : config::knownPlanners()) {
    if (p != config::PlannerKind::kPrm) expected.push_back(p);
  }
  EXPECT_EQ(gridPlanners(), expected);
  EXPECT_EQ(gridPlanners().size(), 7u);
}

TEST(PlanOnGrid, OptimalPlannersAgreeAndTheClockIsInjected) {
  const World w;
  const Vec3 start(2, 2, 3), goal(18, 18, 3);
  double fake_ms = 10.0;
  const auto clock = [&fake_ms] { return fake_ms += 2.5; };
  const GridPlanResult a = planOnGrid(config::PlannerKind::kAstar, w.grid, start, goal, {}, clock);
  const GridPlanResult j = planOnGrid(config::PlannerKind::kJps, w.grid, start, goal, {}, clock);
  EXPECT_DOUBLE_EQ(a.stats.time_ms, 2.5);
  EXPECT_NEAR(pathLength(a.waypoints), pathLength(j.waypoints), 1e-9);
  EXPECT_LT(j.stats.nodes_expanded, a.stats.nodes_expanded);
}

TEST(PlanOnGrid, Statuses) {
  const World w;
  for (const config::PlannerKind planner : gridPlanners()) {
    GridPlannerOptions o;
    o.mcts.max_steps = 50;
    o.mcts.iterations_per_step = 20;
    EXPECT_EQ(planOnGrid(planner, w.grid, Vec3(6.5, 5, 3), Vec3(18, 18, 3), o).status,
              PlanStatus::kStartInCollision)
        << config::toString(planner);
    EXPECT_EQ(planOnGrid(planner, w.grid, Vec3(2, 2, 3), Vec3(16, 3, 3), o).status,
              PlanStatus::kGoalInCollision)
        << config::toString(planner);
    EXPECT_EQ(planOnGrid(planner, w.grid, Vec3(2, 2, 3), Vec3(25, 2, 3), o).status,
              PlanStatus::kGoalInCollision)
        << config::toString(planner);
  }
  World closed;
  closed.shapes.push_back(env::Box{Vec3(6, 13, 0), Vec3(7, 20, 6)});
  closed.grid = OccupancyGrid::fromShapes(closed.bounds, closed.shapes, 0.5, closed.d_safe);
  for (const config::PlannerKind planner : gridPlanners()) {
    GridPlannerOptions o;
    o.mcts.max_steps = 200;
    o.mcts.iterations_per_step = 10;
    EXPECT_EQ(planOnGrid(planner, closed.grid, Vec3(2, 2, 3), Vec3(18, 18, 3), o).status,
              PlanStatus::kNoPath)
        << config::toString(planner);
  }
}

TEST(PlanOnGrid, MisuseThrowsNamingTheProblem) {
  const World w;
  EXPECT_FALSE(config::parse<config::PlannerKind>("rrt"));  // an unknown name never gets here
  try {
    planOnGrid(config::PlannerKind::kPrm, w.grid, Vec3(2, 2, 3), Vec3(18, 18, 3));
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'prm' is not a grid planner"), std::string::npos);
  }
  GridPlannerOptions o;
  o.dynamic_jps.b0 = 0.5;
  try {
    planOnGrid(config::PlannerKind::kDynamicJps, w.grid, Vec3(2, 2, 3), Vec3(18, 18, 3), o);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("DynamicJpsOptions: b0"), std::string::npos);
  }
  o = {};
  o.tdc_jps.momentum = 1.0;
  EXPECT_THROW(o.validate(), std::invalid_argument);
  o = {};
  o.risk.sigma_m = 0.0;
  EXPECT_THROW(o.validate(), std::invalid_argument);
  o = {};
  o.mcts.rollout_greedy = 2.0;
  try {
    o.validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("rollout_greedy"), std::string::npos);
  }
}

TEST(DistanceField, MatchesBruteForce) {
  const OccupancyGrid g = testing::randomGrid(9, 7, 0.08, 5);
  const DistanceField f(g);
  for (int z = 0; z < g.nz(); ++z) {
    for (int y = 0; y < g.ny(); ++y) {
      for (int x = 0; x < g.nx(); ++x) {
        double best = std::numeric_limits<double>::infinity();
        for (int cz = -1; cz <= g.nz(); ++cz) {
          for (int cy = -1; cy <= g.ny(); ++cy) {
            for (int cx = -1; cx <= g.nx(); ++cx) {
              if (!g.blocked(Voxel{cx, cy, cz})) continue;
              best = std::min(best, std::sqrt(1.0 * ((cx - x) * (cx - x) + (cy - y) * (cy - y) +
                                                     (cz - z) * (cz - z))));
            }
          }
        }
        EXPECT_NEAR(f.voxels(Voxel{x, y, z}), best, 1e-9) << x << " " << y << " " << z;
      }
    }
  }
}

TEST(DynamicJps, AdaptiveWeightsGiveALegalBoundedSuboptimalPath) {
  const OccupancyGrid g = testing::randomGrid(60, 1, 0.2, 3);
  const Voxel s{0, 0, 0}, t{59, 59, 0};
  OccupancyGrid open = g;
  open.setBlocked(s, false);
  open.setBlocked(t, false);
  const SearchResult opt = jps(open, s, t);
  const SearchResult dyn = jps(open, s, t, {}, adaptivePriority(DynamicJpsOptions{}));
  ASSERT_EQ(opt.status, PlanStatus::kOk);
  ASSERT_EQ(dyn.status, PlanStatus::kOk);
  EXPECT_GE(dyn.cost, opt.cost - 1e-9);
  EXPECT_LE(dyn.cost, DynamicJpsOptions{}.b0 * opt.cost);
  EXPECT_NEAR(pathCost(open, dyn.path), dyn.cost, 1e-9);
}

TEST(DynamicJps, EvaluationTerms) {
  DynamicJpsOptions o;
  MotionState st;
  st.velocity_mps = Vec3(1, 0, 0);
  // Straight ahead along the previous path: E = 0.
  const std::vector<Vec3> prev{Vec3(0, 0, 0), Vec3(10, 0, 0)};
  const std::vector<Vec3> straight{Vec3(0, 0, 0), Vec3(5, 0, 0), Vec3(10, 0, 0)};
  EXPECT_NEAR(evaluateCandidate(straight, st, prev, o).score, 0.0, 1e-12);
  // Turning back (P = 1), 2 m off the old path on average, one 90° corner of one (V = 1).
  const std::vector<Vec3> back{Vec3(0, 2, 0), Vec3(-4, 2, 0), Vec3(-4, 6, 0)};
  const DynamicEvaluation e = evaluateCandidate(back, st, prev, o);
  EXPECT_NEAR(e.heading_change, 1.0, 1e-12);
  EXPECT_NEAR(e.violation, 1.0, 1e-12);
  const double q = ((2.0) + std::hypot(4.0, 2.0) + std::hypot(4.0, 6.0)) / 3.0 / 2.0;
  EXPECT_NEAR(e.deviation, q, 1e-12);
  EXPECT_NEAR(e.score, 0.5 * 1.0 + 0.3 * q + 0.2 * 1.0, 1e-12);
}

TEST(DynamicJps, ReplanKeepsTheCandidateWithTheLowestEvaluation) {
  const World w;
  MotionState st;
  st.position_m = Vec3(2, 2, 3);
  st.velocity_mps = Vec3(0, 1, 0);
  const Vec3 goal(18, 18, 3);
  const DynamicReplan r = replanDynamicJps(w.grid, st, goal, {});
  ASSERT_EQ(r.search.status, PlanStatus::kOk);
  ASSERT_GE(r.candidate, 0);
  EXPECT_EQ(r.waypoints_m.front(), st.position_m);
  EXPECT_EQ(r.waypoints_m.back(), goal);
  EXPECT_GE(w.minDistance(r.waypoints_m), w.d_safe);
  // No candidate scores lower than the one kept.
  const DynamicJpsOptions o;
  const Voxel s = *w.grid.voxelAt(st.position_m), t = *w.grid.voxelAt(goal);
  for (const Priority& p : {adaptivePriority(o), astarPriority()}) {
    const SearchResult c = jps(w.grid, s, t, o.jps, p);
    const auto cw = toWorld(w.grid, turningPoints(c.path), st.position_m, goal);
    EXPECT_GE(evaluateCandidate(cw, st, {}, o).score, r.evaluation.score - 1e-12);
  }
  st.position_m = Vec3(6.5, 5, 3);
  EXPECT_EQ(replanDynamicJps(w.grid, st, goal, {}).search.status, PlanStatus::kStartInCollision);
}

TEST(TdcJps, ConeFormulaAndClamp) {
  TdcJpsOptions o;
  // Θ = c1·ρ·θ_base + θ_scale/(‖T_c‖ + c2).
  EXPECT_NEAR(coneHalfAngle(5.0, 0.2, o), 2.0 * 0.2 * (kPi / 2) + 3.0 / 6.0, 1e-12);
  EXPECT_NEAR(coneHalfAngle(1e6, 0.0, o), o.theta_min_rad, 1e-12);
  EXPECT_NEAR(coneHalfAngle(0.0, 1.0, o), kPi, 1e-12);
}

TEST(TdcJps, DensificationGrowsWithTheTurn) {
  TdcJpsOptions o;
  const std::vector<Vec3> gentle{Vec3(0, 0, 0), Vec3(10, 0, 0), Vec3(20, 1, 0)};
  const std::vector<Vec3> sharp{Vec3(0, 0, 0), Vec3(10, 0, 0), Vec3(10, 10, 0)};
  EXPECT_EQ(densifyCorners(gentle, o).size(), 3u);           // 5.7° < 15°: untouched
  EXPECT_EQ(densifyCorners(sharp, o).size(), 3u + 2u * 3u);  // 90°: 3 points per side
}

TEST(TdcJps, SmoothingRoundsCornersAndStaysFree) {
  const World w;
  const DistanceField field(w.grid);
  const TdcJpsResult r = tdcJps(w.grid, field, Vec3(2, 2, 3), Vec3(18, 18, 3));
  ASSERT_EQ(r.search.status, PlanStatus::kOk);
  EXPECT_LT(r.repaired_points, r.smoothed_m.size() / 2);
  EXPECT_LT(maxTurningAngle(r.smoothed_m), maxTurningAngle(r.reconstructed_m));
  EXPECT_LE(
      pathLength(r.reconstructed_m),
      pathLength(toWorld(
          w.grid,
          turningPoints(
              jps(w.grid, *w.grid.voxelAt(Vec3(2, 2, 3)), *w.grid.voxelAt(Vec3(18, 18, 3))).path),
          Vec3(2, 2, 3), Vec3(18, 18, 3))) +
          1e-9);
  EXPECT_GE(w.minDistance(r.smoothed_m), w.d_safe);
}

TEST(RiskMap, AstarMatchesDijkstraAndKeepsMoreClearanceThanShortest) {
  const World w;
  const DistanceField field(w.grid);
  const RiskMap risk(w.grid, field, RiskMapOptions{});
  const Voxel s = *w.grid.voxelAt(Vec3(2, 2, 3)), t = *w.grid.voxelAt(Vec3(18, 18, 3));
  const SearchResult d = riskSearch(w.grid, risk, s, t, false);
  const SearchResult a = riskSearch(w.grid, risk, s, t, true);
  ASSERT_EQ(d.status, PlanStatus::kOk);
  EXPECT_NEAR(a.cost, d.cost, 1e-9);
  EXPECT_NEAR(riskPathCost(w.grid, risk, a.path), a.cost, 1e-9);
  EXPECT_LE(a.expansions, d.expansions);
  const SearchResult shortest = astar(w.grid, s, t);
  const auto world = [&](const SearchResult& r) {
    return toWorld(w.grid, r.path, Vec3(2, 2, 3), Vec3(18, 18, 3));
  };
  EXPECT_GT(minClearance(field, world(a), 0.5), minClearance(field, world(shortest), 0.5));
  EXPECT_GT(risk.probability(Voxel{-1, 0, 0}), 0.99);
}

TEST(Mcts, SameSeedSamePathAndReachesTheGoal) {
  const World w;
  const DistanceField field(w.grid);
  const RiskMap risk(w.grid, field, RiskMapOptions{});
  const Voxel s = *w.grid.voxelAt(Vec3(2, 2, 3)), t = *w.grid.voxelAt(Vec3(5, 16, 3));
  MctsOptions o;
  o.iterations_per_step = 100;
  const SearchResult a = mctsPlan(w.grid, risk, s, t, o);
  const SearchResult b = mctsPlan(w.grid, risk, s, t, o);
  ASSERT_EQ(a.status, PlanStatus::kOk);
  EXPECT_EQ(a.path, b.path);
  EXPECT_GT(pathCost(w.grid, a.path), 0.0);
  EXPECT_EQ(a.path.back(), t);
}

TEST(Dwa, FollowsTheGlobalPathPastAnObstacleWithoutTouchingIt) {
  // Nine layers so the floor and ceiling (outside counts as blocked) stay 1.25 m away.
  OccupancyGrid g(40, 40, 9, 0.25);
  for (int z = 0; z < 9; ++z) {
    for (int y = 12; y < 28; ++y) {
      for (int x = 18; x < 22; ++x) g.setBlocked(Voxel{x, y, z}, true);
    }
  }
  const DistanceField field(g);
  const Vec3 start(1.0, 5.0, 1.125), goal(9.0, 5.0, 1.125);
  const GridPlanResult global = planOnGrid(config::PlannerKind::kRiskAstar, g, start, goal);
  ASSERT_EQ(global.status, PlanStatus::kOk);
  DwaOptions o;
  DwaState s;
  s.position_m = start;
  double closest = std::numeric_limits<double>::infinity();
  int steps = 0;
  for (; steps < 1000 && (s.position_m - goal).norm() > 0.3; ++steps) {
    const Vec3 sub_goal = lookaheadPoint(global.waypoints, s.position_m, 1.0);
    const DwaCommand c = dwaStep(s, sub_goal, field, o);
    s = dwaPropagate(s, c.v_mps, c.omega_radps, o.dt_s);
    closest = std::min(closest, field.interpolate(s.position_m));
  }
  EXPECT_LT((s.position_m - goal).norm(), 0.3) << "after " << steps << " steps";
  EXPECT_GE(closest, o.min_clearance_m - 1e-9);
  o.v_max_mps = -1.0;
  try {
    dwaStep(s, goal, field, o);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("v_max_mps"), std::string::npos);
  }
}

TEST(Dwa, LookaheadWalksAlongThePath) {
  const std::vector<Vec3> path{Vec3(0, 0, 0), Vec3(4, 0, 0), Vec3(4, 4, 0)};
  EXPECT_TRUE(lookaheadPoint(path, Vec3(1, 1, 0), 1.0).isApprox(Vec3(2, 0, 0)));
  EXPECT_TRUE(lookaheadPoint(path, Vec3(3.5, 0, 0), 2.0).isApprox(Vec3(4, 1.5, 0)));
  EXPECT_TRUE(lookaheadPoint(path, Vec3(4, 3, 0), 5.0).isApprox(Vec3(4, 4, 0)));
}

}  // namespace
}  // namespace swarm::grid
