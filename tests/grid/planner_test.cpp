#include "swarm/grid/planner.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "grid_test_util.h"
#include "swarm/core/constants.h"
#include "swarm/grid/distance_field.h"
#include "swarm/grid/dwa.h"
#include "swarm/grid/moves.h"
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
  o.tdc_jps.mu = 1.0;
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

TEST(DynamicJps, AdaptiveWeightsAreThePaperFormula) {
  Priority p = adaptivePriority(DynamicJpsOptions{});
  p.horizon = 10.0;  // D
  // f = a0^(1−h/D)·g + b0^(h/D)·h with a0 = 1.5, b0 = 2, g = 3, h = 5.
  EXPECT_NEAR(p(3.0, 5.0), std::pow(1.5, 0.5) * 3.0 + std::pow(2.0, 0.5) * 5.0, 1e-12);
  EXPECT_NEAR(p(3.0, 0.0), 1.5 * 3.0, 1e-12);
  EXPECT_NEAR(p(3.0, 10.0), 3.0 + 2.0 * 10.0, 1e-12);
  // D is the Euclidean start–target distance: (0,0,0)→(3,4,0) is 5 voxels.
  EXPECT_NEAR(euclideanDistance(Voxel{0, 0, 0}, Voxel{3, 4, 0}), 5.0, 1e-12);
}

TEST(DynamicJps, MotionModelAndWindowAreThePapers) {
  DynamicJpsOptions o;
  MotionState s;
  s.v_mps = 2.0;
  s.phi_rad = kPi / 2;
  // x += v·cosθ·cosφ·Δt, y += v·cosθ·sinφ·Δt, z += v·sinθ·Δt, φ += ω_φ·Δt.
  MotionState n = propagateMotion(s, 2.0, 0.0, 0.5, 0.1);
  EXPECT_NEAR(n.position_m.x(), 0.0, 1e-12);
  EXPECT_NEAR(n.position_m.y(), 0.2, 1e-12);
  EXPECT_NEAR(n.phi_rad, kPi / 2 + 0.05, 1e-12);
  s.theta_rad = kPi / 6;
  n = propagateMotion(s, 2.0, 0.3, 0.0, 0.1);
  EXPECT_NEAR(n.position_m.z(), 2.0 * 0.5 * 0.1, 1e-12);
  EXPECT_NEAR(n.position_m.y(), 2.0 * std::cos(kPi / 6) * 0.1, 1e-12);
  EXPECT_NEAR(n.theta_rad, kPi / 6 + 0.03, 1e-12);
  // Window: v ± a_v·Δt, ω ± a_ω·Δt (a_v = 3, a_ω = 3, Δt = 0.1).
  s.omega_phi_radps = 1.0;
  const VelocityWindow w = velocityWindow(s, o);
  EXPECT_NEAR(w.v_lo, 1.7, 1e-12);
  EXPECT_NEAR(w.v_hi, 2.3, 1e-12);
  EXPECT_NEAR(w.omega_phi_lo, 0.7, 1e-12);
  EXPECT_NEAR(w.omega_phi_hi, 1.3, 1e-12);
  EXPECT_NEAR(w.omega_theta_lo, -0.3, 1e-12);
  // V: excess over v_max = 10 and ω_max = π/2, each over its limit.
  EXPECT_NEAR(limitViolation(5.0, 0.0, 1.0, o), 0.0, 1e-12);
  EXPECT_NEAR(limitViolation(10.5, 0.0, 0.0, o), 0.05, 1e-12);
  EXPECT_NEAR(limitViolation(-1.0, 0.0, kPi, o), 0.1 + 1.0, 1e-12);
  const MotionState m = motionStateFrom(Vec3(1, 2, 3), Vec3(0, 3, 4));
  EXPECT_NEAR(m.v_mps, 5.0, 1e-12);
  EXPECT_NEAR(m.phi_rad, kPi / 2, 1e-12);
  EXPECT_NEAR(m.theta_rad, std::asin(0.8), 1e-12);
}

TEST(DynamicJps, EvaluationTerms) {
  DynamicJpsOptions o;
  const std::vector<Vec3> reference{Vec3(0, 0, 0), Vec3(10, 0, 0)};
  // Flying along the reference at 2 m/s: P = 0, Q = 0, V = 0.
  std::vector<MotionState> along{motionStateFrom(Vec3(0, 0, 0), Vec3(2, 0, 0))};
  for (int k = 0; k < 4; ++k) along.push_back(propagateMotion(along.back(), 2.0, 0, 0, 0.5));
  EXPECT_NEAR(evaluateCandidate(along, 2.0, 0, 0, reference, o).score, 0.0, 1e-12);
  // 1 m beside it, heading 90° off, 11 m/s: P = 1/2, Q = 1/2, V = 0.1.
  MotionState off = motionStateFrom(Vec3(3, 1, 0), Vec3(0, 11, 0));
  const std::vector<MotionState> beside{off, off};
  const DynamicEvaluation e = evaluateCandidate(beside, 11.0, 0, 0, reference, o);
  EXPECT_NEAR(e.heading_change, 0.5, 1e-12);
  EXPECT_NEAR(e.deviation, 1.0 / 2.0, 1e-12);
  EXPECT_NEAR(e.violation, 0.1, 1e-12);
  EXPECT_NEAR(e.score, 0.5 * 0.5 + 0.3 * 0.5 + 0.2 * 0.1, 1e-12);
}

TEST(DynamicJps, ReplanStartsWithTheFreeCommandOfLowestPhi) {
  const World w;
  const DynamicJpsOptions o;
  const MotionState st = motionStateFrom(Vec3(2, 2, 3), Vec3(0, 2, 0));
  const Vec3 goal(18, 18, 3);
  const std::vector<Vec3> previous{Vec3(2, 2, 3), Vec3(2, 10, 3), Vec3(18, 18, 3)};
  const DynamicReplan r = replanDynamicJps(w.grid, st, goal, previous, o);
  ASSERT_EQ(r.search.status, PlanStatus::kOk);
  ASSERT_TRUE(r.command_found);
  EXPECT_EQ(r.waypoints_m.front(), st.position_m);
  EXPECT_EQ(r.waypoints_m.back(), goal);
  EXPECT_TRUE(r.waypoints_m[1].isApprox(r.chosen.trajectory.back().position_m));
  EXPECT_TRUE(pathFree(w.grid, r.waypoints_m));
  EXPECT_GE(w.minDistance(r.waypoints_m), w.d_safe);
  // The command lies in the window, and no free candidate of the window scores lower.
  const VelocityWindow win = velocityWindow(st, o);
  EXPECT_GE(r.chosen.v_mps, win.v_lo - 1e-12);
  EXPECT_LE(r.chosen.v_mps, win.v_hi + 1e-12);
  const auto all = dynamicWindow(w.grid, st, previous, o);
  EXPECT_EQ(all.size(), 5u * 3u * 5u);
  for (const DynamicCandidate& c : all) {
    if (c.free) EXPECT_GE(c.evaluation.score, r.chosen.evaluation.score - 1e-12);
  }
  // Flying along +y with the previous path ahead, the kept command keeps flying along it.
  EXPECT_GT(r.chosen.trajectory.back().position_m.y(), st.position_m.y());
  MotionState blocked = st;
  blocked.position_m = Vec3(6.5, 5, 3);
  EXPECT_EQ(replanDynamicJps(w.grid, blocked, goal, {}).search.status,
            PlanStatus::kStartInCollision);
}

TEST(TdcJps, ConeAngleIsThePaperFormulaUnclamped) {
  TdcJpsOptions o;
  // Θ = c1·ρ·θ_base + θ_scale/(‖T_c‖ + c2) (§3.2), no clamp.
  EXPECT_NEAR(coneAngle(5.0, 0.2, o), 5.0 * 0.2 * (kPi / 2) + 3.0 / 6.0, 1e-12);
  EXPECT_NEAR(coneAngle(1e6, 0.0, o), 3.0 / (1e6 + 1.0), 1e-15);
  EXPECT_NEAR(coneAngle(0.0, 1.0, o), 5.0 * kPi / 2 + 3.0, 1e-12);
}

TEST(TdcJps, ConeKeepsTwoOfSevenInThePapersExample) {
  // §3.2: a node reached by a volumetric-diagonal move has 7 candidate directions (the move
  // and its sub-moves); T_c = (2/3, 1/3, 2/3), Θ = 90° keeps 2 of them.
  std::uint32_t candidates = 0;
  for (int dz = 0; dz <= 1; ++dz) {
    for (int dy = 0; dy <= 1; ++dy) {
      for (int dx = 0; dx <= 1; ++dx) {
        if (dx + dy + dz > 0) candidates |= 1u << directionIndex(dx, dy, dz);
      }
    }
  }
  ASSERT_EQ(__builtin_popcount(candidates), 7);
  const std::uint32_t kept = coneSuccessors(candidates, Vec3(2.0, 1.0, 2.0) / 3.0, kPi / 2);
  // θ((1,1,1), T_c) = acos(5/(3√3)) = 15.8°, θ((1,0,1), T_c) = acos(4/(3√2)) = 19.5°; the next
  // closest, (1,1,0) and (0,1,1), lie at 45° = Θ/2 exactly and are pruned.
  EXPECT_EQ(kept, (1u << directionIndex(1, 1, 1)) | (1u << directionIndex(1, 0, 1)));
  // The wider cone Θ = 95° takes in the two at 45° as well, but not (1,0,0) at 48.2°.
  EXPECT_EQ(__builtin_popcount(coneSuccessors(candidates, Vec3(2, 1, 2), 95.0 * kPi / 180)), 4);
}

TEST(TdcJps, ConeSearchIsCompleteThroughItsDeferredSuccessors) {
  const World w;
  const Voxel s = *w.grid.voxelAt(Vec3(2, 2, 3)), t = *w.grid.voxelAt(Vec3(18, 18, 3));
  // The walls force detours away from the goal direction that the cone prunes at first.
  const SearchResult cone = tdcJpsSearch(w.grid, s, t, TdcJpsOptions{});
  ASSERT_EQ(cone.status, PlanStatus::kOk);
  EXPECT_TRUE(cone.used_deferred);
  EXPECT_NEAR(pathCost(w.grid, cone.path), cone.cost, 1e-9);
  EXPECT_GE(cone.cost, jps(w.grid, s, t).cost - 1e-9);
  // In open space the cone goes straight at the goal: one expansion per jump point.
  const OccupancyGrid open(30, 30, 1, 1.0);
  const SearchResult straight = tdcJpsSearch(open, Voxel{0, 0, 0}, Voxel{29, 29, 0}, {});
  ASSERT_EQ(straight.status, PlanStatus::kOk);
  EXPECT_FALSE(straight.used_deferred);
  EXPECT_NEAR(straight.cost, 29 * kSqrt2, 1e-9);
  EXPECT_LE(straight.expansions, jps(open, Voxel{0, 0, 0}, Voxel{29, 29, 0}).expansions);
}

TEST(TdcJps, DensificationStepIsThePaperFormula) {
  TdcJpsOptions o;
  o.ds_min_m = 0.1;
  o.ds_max_m = 1.0;
  o.corner_range_m = 1.0;
  // step = max(Δs_min, Δs_max·(1 − 0.8·min(1, angle/(π/4)))).
  EXPECT_NEAR(densifyStep(kPi / 2, o), 0.2, 1e-12);
  EXPECT_NEAR(densifyStep(kPi / 8, o), 0.6, 1e-12);
  o.ds_min_m = 0.3;
  EXPECT_NEAR(densifyStep(kPi / 2, o), 0.3, 1e-12);
  o.ds_min_m = 0.1;
  // 90° corner at (10,0,0): 9 m at Δs_max = 1 then 1 m (R) at 0.2 on each side: 1 + 2·(9 + 5).
  const std::vector<Vec3> sharp{Vec3(0, 0, 0), Vec3(10, 0, 0), Vec3(10, 10, 0)};
  const std::vector<Vec3> d = densifyCorners(sharp, o);
  ASSERT_EQ(d.size(), 29u);
  EXPECT_TRUE(d[9].isApprox(Vec3(9, 0, 0)));
  EXPECT_TRUE(d[10].isApprox(Vec3(9.2, 0, 0)));
  EXPECT_TRUE(d[14].isApprox(Vec3(10, 0, 0)));
  // 5.7° ≤ π/6 is no corner: uniform Δs_max only (10 m and 10.05 m: 10 pieces each).
  const std::vector<Vec3> gentle{Vec3(0, 0, 0), Vec3(10, 0, 0), Vec3(20, 1, 0)};
  EXPECT_EQ(densifyCorners(gentle, o).size(), 1u + 10u + 10u);
}

TEST(TdcJps, CurvatureIsTheTableOneFormula) {
  TdcJpsOptions o;
  // Unit circle, 90° apart: A = p3 − p1 = (−2,0,0), B = p3 − 2p2 + p1 = (0,−2,0);
  // ṗ = A/(2h), p̈ = B/h², κ = ‖ṗ × p̈‖/‖ṗ‖³ = 4‖A×B‖/‖A‖³ = 4·4/8 = 2.
  const std::vector<Vec3> quarter{Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(-1, 0, 0)};
  const SmoothingObjective q = smoothingObjective(quarter, quarter, o);
  EXPECT_NEAR(q.kappa[1], 2.0, 1e-12);
  // End point i = 1: ṗ = (p2 − p1)/h, p̈ = (p3 − 2p2 + p1)/h²: ‖(−1,1,0) × (0,−2,0)‖/(√2)³.
  EXPECT_NEAR(q.kappa[0], 2.0 / std::pow(std::sqrt(2.0), 3), 1e-12);
  // 60° steps on a circle of radius 2: κ = 2/(R(1 + cos δ)) = 2/3.
  const double r = 2.0;
  std::vector<Vec3> arc;
  for (int k = 0; k < 3; ++k)
    arc.emplace_back(r * std::cos(k * kPi / 3), r * std::sin(k * kPi / 3), 0);
  EXPECT_NEAR(smoothingObjective(arc, arc, o).kappa[1], 2.0 / 3.0, 1e-12);
  // J terms by hand: κ = (1/√2, 2, 1/√2), κ_max = 1, h_2 = √2:
  // J_c = 1, J_cs = 2(2 − 1/√2)², J_ps = ‖(0,−2,0)‖²/h⁴ = 1, J_de = 0.
  EXPECT_NEAR(q.j_c, 1.0, 1e-12);
  EXPECT_NEAR(q.j_cs, 2.0 * std::pow(2.0 - 1.0 / std::sqrt(2.0), 2), 1e-12);
  EXPECT_NEAR(q.j_ps, 1.0, 1e-12);
  EXPECT_NEAR(q.j_de, 0.0, 1e-12);
  EXPECT_NEAR(q.j, o.alpha * q.j_c + o.beta * q.j_cs + o.gamma * q.j_ps, 1e-12);
}

TEST(TdcJps, AnalyticGradientMatchesFiniteDifferences) {
  TdcJpsOptions o;
  o.kappa_max_per_m = 0.3;  // so that J_c is active
  std::vector<Vec3> p_init, p;
  for (int i = 0; i < 8; ++i) {
    p_init.emplace_back(i, 0.3 * (i % 3), 0.1 * i * i / 8.0);
    p.push_back(p_init.back() + Vec3(0.05 * std::sin(i), 0.07 * std::cos(2 * i), 0.03 * i));
  }
  const SmoothingObjective obj = smoothingObjective(p, p_init, o);
  EXPECT_GT(obj.j_c, 0.0);
  for (std::size_t i = 1; i + 1 < p.size(); ++i) {
    for (int a = 0; a < 3; ++a) {
      std::vector<Vec3> plus = p, minus = p;
      plus[i][a] += 1e-6;
      minus[i][a] -= 1e-6;
      const double fd =
          (smoothingObjective(plus, p_init, o).j - smoothingObjective(minus, p_init, o).j) / 2e-6;
      EXPECT_NEAR(obj.gradient[i][a], fd, 1e-5 * std::max(1.0, std::abs(fd))) << i << " " << a;
    }
  }
  EXPECT_EQ(obj.gradient.front(), Vec3::Zero());
  EXPECT_EQ(obj.gradient.back(), Vec3::Zero());
}

TEST(TdcJps, SmoothingLowersJConvergesAndNeverComesCloserThanDSafe) {
  const World w;
  const TdcJpsOptions o;
  const TdcJpsResult r = tdcJps(w.grid, Vec3(2, 2, 3), Vec3(18, 18, 3), o);
  ASSERT_EQ(r.search.status, PlanStatus::kOk);
  ASSERT_EQ(r.smoothed_m.size(), r.densified_m.size());
  EXPECT_LT(r.iterations, o.max_iterations);  // stopped by a convergence test
  const double j0 = smoothingObjective(r.densified_m, r.densified_m, o).j;
  const double j1 = smoothingObjective(r.smoothed_m, r.densified_m, o).j;
  EXPECT_LT(j1, j0);
  EXPECT_LT(maxTurningAngle(r.smoothed_m), maxTurningAngle(r.reconstructed_m));
  // Reconstruction (§3.3) never lengthens the cone search's path (which, pruned, may be
  // longer than JPS's optimum, as in the paper's Table 2).
  EXPECT_LE(pathLength(r.reconstructed_m), pathLength(toWorld(w.grid, turningPoints(r.search.path),
                                                              Vec3(2, 2, 3), Vec3(18, 18, 3))) +
                                               1e-9);
  EXPECT_TRUE(pathFree(w.grid, r.smoothed_m));
  EXPECT_GE(w.minDistance(r.smoothed_m), w.d_safe);
  EXPECT_EQ(r.smoothed_m.front(), Vec3(2, 2, 3));
  EXPECT_EQ(r.smoothed_m.back(), Vec3(18, 18, 3));
}

TEST(TdcJps, LearningRateDecaysAndMaxIterationsStop) {
  const std::vector<Vec3> corner{Vec3(1, 1, 1), Vec3(5, 1, 1), Vec3(5, 5, 1)};
  const OccupancyGrid open(12, 12, 3, 0.5);
  TdcJpsOptions o;
  o.j_threshold = 0.0;
  o.j_tolerance = 0.0;
  o.max_iterations = 7;
  int iterations = 0;
  smoothPath(open, densifyCorners(corner, o), o, &iterations);
  EXPECT_EQ(iterations, 7);
  o = {};
  smoothPath(open, densifyCorners(corner, o), o, &iterations);
  EXPECT_LT(iterations, o.max_iterations);
}

TEST(TdcJps, LearningRateIsThePapersDecay) {
  // η^(k) = η^(k−1) for 0 < k < K_decay, ρ·η^(k−1) from K_decay on (§3.4.2): with η^(0) = 0.01,
  // ρ = 0.5, K_decay = 3 the rates of iterations 0..5 are 0.01, 0.01, 0.01, 0.005, 0.0025,
  // 0.00125.
  TdcJpsOptions o;
  o.eta = 0.01;
  o.eta_decay = 0.5;
  o.k_decay = 3;
  const std::vector<double> expected{0.01, 0.01, 0.01, 0.005, 0.0025, 0.00125};
  double eta = o.eta;
  for (int k = 0; k < static_cast<int>(expected.size()); ++k) {
    eta = learningRate(eta, k, o);
    EXPECT_DOUBLE_EQ(eta, expected[static_cast<std::size_t>(k)]) << "k = " << k;
  }
  // The defaults (η^(0) = 0.01, ρ = 0.98, K_decay = 50): η^(49) = 0.01, η^(50) = 0.0098,
  // η^(60) = 0.01·0.98^11 = 0.0080073135...
  o = {};
  eta = o.eta;
  for (int k = 0; k <= 60; ++k) {
    eta = learningRate(eta, k, o);
    if (k == 49) EXPECT_DOUBLE_EQ(eta, 0.01);
    if (k == 50) EXPECT_DOUBLE_EQ(eta, 0.0098);
  }
  EXPECT_NEAR(eta, 0.008007313507497959, 1e-15);
}

TEST(TdcJps, SmoothingStopsWhenTheConvergenceTestHoldsAndNotBefore) {
  // §3.4.2: J below the threshold, or |ΔJ| below the tolerance for j_patience iterations in a
  // row; a larger change starts the count again.
  TdcJpsOptions o;
  o.j_threshold = 0.1;
  o.j_tolerance = 0.01;
  o.j_patience = 3;
  SmoothingConvergence flat(o);
  EXPECT_FALSE(flat.converged(10.0));   // no ΔJ yet
  EXPECT_FALSE(flat.converged(5.0));    // |ΔJ| = 5
  EXPECT_FALSE(flat.converged(4.995));  // 1 flat
  EXPECT_FALSE(flat.converged(4.99));   // 2 flat
  EXPECT_FALSE(flat.converged(4.0));    // |ΔJ| = 0.99: the count restarts
  EXPECT_FALSE(flat.converged(3.995));  // 1
  EXPECT_FALSE(flat.converged(3.99));   // 2
  EXPECT_TRUE(flat.converged(3.985));   // 3 in a row
  SmoothingConvergence at_threshold(o);
  EXPECT_FALSE(at_threshold.converged(0.1));  // not below
  EXPECT_TRUE(at_threshold.converged(0.09));
  // smoothPath stops on these tests: a tolerance no ΔJ exceeds stops it after j_patience
  // iterations (the first has no ΔJ), exactly; a threshold above J before the first step.
  const std::vector<Vec3> corner{Vec3(1, 1, 1), Vec3(5, 1, 1), Vec3(5, 5, 1)};
  const OccupancyGrid open(12, 12, 3, 0.5);
  o = {};
  o.j_threshold = 0.0;
  o.j_tolerance = 1e9;
  o.j_patience = 5;
  int iterations = -1;
  smoothPath(open, densifyCorners(corner, o), o, &iterations);
  EXPECT_EQ(iterations, 5);
  o.j_tolerance = 0.0;
  o.j_threshold = 1e9;
  const std::vector<Vec3> p_init = densifyCorners(corner, o);
  EXPECT_EQ(smoothPath(open, p_init, o, &iterations), p_init);
  EXPECT_EQ(iterations, 0);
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

TEST(RiskMap, ClearanceCostSwitchesAtTheSafeRadius) {
  // Eq. 9: P_c·100/r inside r_s, P_c·1/r outside.
  EXPECT_NEAR(clearanceCost(0.5, 0.5, 1.0), 100.0, 1e-12);
  EXPECT_NEAR(clearanceCost(0.5, 2.0, 1.0), 0.25, 1e-12);
  EXPECT_NEAR(clearanceCost(0.8, 1.0, 1.0), 0.8, 1e-12);  // r = r_s is outside
  EXPECT_NEAR(clearanceCost(0.0, 0.5, 1.0), 0.0, 1e-12);
  // A 1×1×1 grid: the cell centre is 0.5 voxel (0.5 m) from the outside, which counts as
  // blocked: p = exp(−0.25/2), factor = 1 + w_r·p + w_c·p·100/0.5.
  const OccupancyGrid one(1, 1, 1, 1.0);
  const DistanceField field(one);
  RiskMapOptions o;
  const RiskMap risk(one, field, o);
  const double p = std::exp(-field.metres(Voxel{0, 0, 0}) * field.metres(Voxel{0, 0, 0}) / 2.0);
  EXPECT_NEAR(risk.probability(Voxel{0, 0, 0}), p, 1e-12);
  EXPECT_NEAR(risk.enterCost(one.index(Voxel{0, 0, 0}), 1.0),
              1.0 + o.risk_weight * p +
                  o.clearance_weight * clearanceCost(p, field.metres(Voxel{0, 0, 0}), o.r_s_m),
              1e-12);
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
  const RiskMap risk(g, field, RiskMapOptions{});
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
    const DwaCommand c = dwaStep(s, sub_goal, field, risk, o);
    s = dwaPropagate(s, c.v_mps, c.omega_radps, o.dt_s);
    closest = std::min(closest, field.interpolate(s.position_m));
  }
  EXPECT_LT((s.position_m - goal).norm(), 0.3) << "after " << steps << " steps";
  EXPECT_GE(closest, o.min_clearance_m - 1e-9);
  o.v_max_mps = -1.0;
  try {
    dwaStep(s, goal, field, risk, o);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("v_max_mps"), std::string::npos);
  }
}

TEST(Dwa, CostIsThePapersG) {
  // 9×9×9 free voxels of 1 m: the centre is 5 m from the outside (blocked), P_c = exp(−25/2).
  const OccupancyGrid g(9, 9, 9, 1.0);
  const DistanceField field(g);
  const RiskMap risk(g, field, RiskMapOptions{});
  DwaState centre;
  centre.position_m = Vec3(4.5, 4.5, 4.5);
  DwaOptions o;
  o.alpha = 2.0;
  // G = α·√(3² + 4²) + β·P_c·1/r (r = 5 ≥ r_s) + γ·(v_max − v) (Eq. 6–10).
  const DwaCost c = dwaCost({centre, centre}, 0.4, Vec3(7.5, 8.5, 4.5), field, risk, o);
  const double p_c = std::exp(-12.5);
  EXPECT_NEAR(c.to_goal, 5.0, 1e-12);
  EXPECT_NEAR(c.clearance, p_c / 5.0, 1e-12);
  EXPECT_NEAR(c.velocity, 0.6, 1e-12);
  EXPECT_NEAR(c.g, 2.0 * 5.0 + p_c / 5.0 + 0.6, 1e-12);
  // The command stays inside the dynamic window: |Δv| ≤ a_max·dt, |Δω| ≤ alpha_max·dt.
  centre.v_mps = 0.5;
  const DwaCommand cmd = dwaStep(centre, Vec3(7.5, 8.5, 4.5), field, risk, o);
  ASSERT_TRUE(cmd.admissible);
  EXPECT_LE(std::abs(cmd.v_mps - 0.5), o.a_max_mps2 * o.dt_s + 1e-12);
  EXPECT_LE(std::abs(cmd.omega_radps), o.alpha_max_radps2 * o.dt_s + 1e-12);
}

TEST(Dwa, PropagateIsTheUnicycleArcOfEquationsFourAndFive) {
  // Eq. 1–2 integrated over dt at constant (v, ω) (Eq. 4–5): straight for ω = 0,
  // Δx = (v/ω)(sin(θ + ω·dt) − sin θ), Δy = (v/ω)(cos θ − cos(θ + ω·dt)) otherwise.
  DwaState s;
  s.position_m = Vec3(1, 2, 3);
  s.yaw_rad = kPi / 6.0;
  // ω = 0: v·dt = 1 m along 30°: (cos 30°, sin 30°) = (0.8660254..., 0.5).
  DwaState n = dwaPropagate(s, 2.0, 0.0, 0.5);
  EXPECT_NEAR(n.position_m.x(), 1.8660254037844387, 1e-12);
  EXPECT_NEAR(n.position_m.y(), 2.5, 1e-12);
  EXPECT_EQ(n.position_m.z(), 3.0);
  EXPECT_DOUBLE_EQ(n.yaw_rad, kPi / 6.0);
  EXPECT_EQ(n.v_mps, 2.0);
  EXPECT_EQ(n.omega_radps, 0.0);
  // A left quarter circle heading east: v = 1 m/s, ω = π/2 rad/s, dt = 1 s, radius 2/π:
  // Δ = (2/π, 2/π), heading north.
  s.yaw_rad = 0.0;
  n = dwaPropagate(s, 1.0, kPi / 2.0, 1.0);
  EXPECT_NEAR(n.position_m.x(), 1.0 + 0.6366197723675814, 1e-12);
  EXPECT_NEAR(n.position_m.y(), 2.0 + 0.6366197723675814, 1e-12);
  EXPECT_NEAR(n.yaw_rad, kPi / 2.0, 1e-12);
  EXPECT_EQ(n.omega_radps, kPi / 2.0);
  // A right quarter circle heading north: Δ = (2/π, 2/π), heading east.
  s.yaw_rad = kPi / 2.0;
  n = dwaPropagate(s, 1.0, -kPi / 2.0, 1.0);
  EXPECT_NEAR(n.position_m.x(), 1.0 + 0.6366197723675814, 1e-12);
  EXPECT_NEAR(n.position_m.y(), 2.0 + 0.6366197723675814, 1e-12);
  EXPECT_NEAR(n.yaw_rad, 0.0, 1e-12);
  // The yaw wraps: 3 + 1·0.5 = 3.5 rad is −2.7831853... rad; no speed, no motion.
  s.yaw_rad = 3.0;
  n = dwaPropagate(s, 0.0, 1.0, 0.5);
  EXPECT_NEAR(n.yaw_rad, -2.7831853071795862, 1e-12);
  EXPECT_EQ(n.position_m, s.position_m);
  // Ten intervals of 0.1 s of one command are one arc of 1 s (Eq. 4's sum over intervals), and
  // the arc tends to the straight line as ω → 0 (continuous in ω).
  s.yaw_rad = 0.3;
  DwaState stepped = s;
  for (int k = 0; k < 10; ++k) stepped = dwaPropagate(stepped, 0.8, 0.6, 0.1);
  const DwaState arc = dwaPropagate(s, 0.8, 0.6, 1.0);
  EXPECT_LT((stepped.position_m - arc.position_m).norm(), 1e-12);
  EXPECT_NEAR(stepped.yaw_rad, arc.yaw_rad, 1e-12);
  EXPECT_LT((dwaPropagate(s, 1.0, 1e-7, 1.0).position_m - dwaPropagate(s, 1.0, 0.0, 1.0).position_m)
                .norm(),
            1e-7);
}

TEST(Dwa, NoTrajectoryLeavesTheGrid) {
  // Outside the grid counts as blocked. 0.3 m from the +x border, heading out at 0.5 m/s with a
  // goal beyond it: every command of the window (v ≥ 0.45 m/s for 1 s) leaves the grid, where the
  // clamped distance field still reads 1 m, so none is admissible and the command brakes.
  const OccupancyGrid g(9, 9, 9, 1.0);
  const DistanceField field(g);
  const RiskMap risk(g, field, RiskMapOptions{});
  DwaState s;
  s.position_m = Vec3(8.7, 4.5, 4.5);
  s.v_mps = 0.5;
  const DwaOptions o;
  const DwaCommand out = dwaStep(s, Vec3(20, 4.5, 4.5), field, risk, o);
  EXPECT_FALSE(out.admissible);
  EXPECT_NEAR(out.v_mps, 0.45, 1e-12);
  // 2 m further in, the same state keeps inside and moves on.
  s.position_m = Vec3(6.7, 4.5, 4.5);
  EXPECT_TRUE(dwaStep(s, Vec3(20, 4.5, 4.5), field, risk, o).admissible);
}

TEST(Dwa, LookaheadWalksAlongThePath) {
  const std::vector<Vec3> path{Vec3(0, 0, 0), Vec3(4, 0, 0), Vec3(4, 4, 0)};
  EXPECT_TRUE(lookaheadPoint(path, Vec3(1, 1, 0), 1.0).isApprox(Vec3(2, 0, 0)));
  EXPECT_TRUE(lookaheadPoint(path, Vec3(3.5, 0, 0), 2.0).isApprox(Vec3(4, 1.5, 0)));
  EXPECT_TRUE(lookaheadPoint(path, Vec3(4, 3, 0), 5.0).isApprox(Vec3(4, 4, 0)));
}

}  // namespace
}  // namespace swarm::grid
