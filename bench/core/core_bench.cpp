/// swarm_bench_core: the core pipeline's speed, each figure beside a baseline measured in the
/// same run. Prints one JSON object. Not a test: the numbers depend on the machine.
///
/// - roadmap build for 1k, 5k and 20k milestones among ~100k obstacle points: ours (nanoflann
///   kNN + sphere-traced edges, 1 and 2 threads) against OMPL 1.5's PRM::growRoadmap with the
///   same validity checker and k;
/// - plan = query + shortening + spline fit per vehicle at 5k milestones;
/// - conflict check of all pairs of 64 trajectories against a fixed 1 ms sampler, and the first
///   conflict by spacetime boxes against steps under one global speed bound, there and on a
///   64-vehicle lane grid that waits and hovers side by side.

#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/planners/prm/PRM.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <iostream>
#include <nlohmann/json.hpp>

#include "swarm/conflict/conflict.h"
#include "swarm/core/random.h"
#include "swarm/plan/pipeline.h"
#include "swarm/spline/trajectory_fit.h"

namespace {

using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

/// The check before spacetime boxes, kept as the baseline: one speed bound (the hodographs'
/// hulls) for the whole time, steps of (d − required)/(v̄_a + v̄_b) everywhere. True on a conflict.
bool globalBoundConflict(const swarm::conflict::TimedCurve& a, const swarm::conflict::TimedCurve& b,
                         double required_m) {
  const double v_sum = std::max(
      a.curve->derivativeCurve().hullNormBound() + b.curve->derivativeCurve().hullNormBound(),
      1e-9);
  const double t1 = std::max(a.endTime(), b.endTime());
  const double min_step = 1e-3 / v_sum;
  for (double t = std::min(a.beginTime(), b.beginTime());;) {
    const double d = (a.positionAt(t) - b.positionAt(t)).norm();
    if (swarm::conflict::undercuts(d, required_m)) return true;
    if (t >= t1) return false;
    t = std::min(t1, t + std::max(min_step, (d - required_m) / v_sum));
  }
}

/// The first conflict of every pair (what the negotiation asks), by spacetime boxes and by the
/// global-bound baseline, timed in the same run.
nlohmann::json firstConflictBoxesAgainstGlobalBound(
    const std::vector<swarm::conflict::TimedCurve>& timed, double required_m) {
  swarm::conflict::CheckOptions first_only;
  first_only.first_conflict_only = true;
  auto t0 = Clock::now();
  int boxes = 0;
  for (std::size_t i = 0; i < timed.size(); ++i) {
    for (std::size_t j = i + 1; j < timed.size(); ++j) {
      boxes +=
          swarm::conflict::checkSeparation(timed[i], timed[j], required_m, first_only).inConflict();
    }
  }
  const double boxes_ms = msSince(t0);
  t0 = Clock::now();
  int global = 0;
  for (std::size_t i = 0; i < timed.size(); ++i) {
    for (std::size_t j = i + 1; j < timed.size(); ++j) {
      global += globalBoundConflict(timed[i], timed[j], required_m);
    }
  }
  const double global_ms = msSince(t0);
  return {{"first_conflict_boxes_ms", boxes_ms},
          {"first_conflict_global_bound_ms", global_ms},
          {"first_conflicts", boxes},
          {"global_bound_conflicts", global},
          {"global_bound_over_boxes", global_ms / boxes_ms}};
}

/// A 60 x 60 x 12 m ruin: random boxes and pillars whose surfaces give ~90k points.
swarm::config::Scenario benchWorld(int samples) {
  swarm::config::Scenario s;
  s.name = "bench";
  s.source_path = "bench";
  s.bounds = {{0, 0, 0}, {60, 60, 12}};
  swarm::SeededRng rng(2024);
  for (int i = 0; i < 70; ++i) {
    const swarm::Vec3 c(rng.uniform(5, 55), rng.uniform(5, 55), rng.uniform(0, 8));
    const swarm::Vec3 h(rng.uniform(0.5, 2.5), rng.uniform(0.5, 2.5), rng.uniform(0.5, 4));
    s.obstacles.push_back(swarm::env::Box{c - h, c + h});
  }
  for (int i = 0; i < 40; ++i) {
    s.obstacles.push_back(swarm::env::Cylinder{
        {rng.uniform(3, 57), rng.uniform(3, 57), 0}, rng.uniform(0.3, 1.0), 12.0});
  }
  s.obstacle_point_spacing_m = 0.3;
  s.limits = {0.3, 1.0, 1.0, 0.1};
  s.roadmap = {7, samples, 10, 6.0, 50};
  s.separation_m = 1.0;
  s.vehicles = {{swarm::VehicleId(1), {1, 1, 1}, {59, 59, 11}, {}}};
  return s;
}

/// OMPL's PRM grown to n milestones with the same validity rule (clearance ≥ d_safe) and k.
double omplRoadmapMs(const swarm::config::Scenario& s, const swarm::env::ClearanceMap& map,
                     double d_safe, int n, std::size_t* edges) {
  namespace ob = ompl::base;
  auto space = std::make_shared<ob::RealVectorStateSpace>(3);
  ob::RealVectorBounds b(3);
  for (int d = 0; d < 3; ++d) {
    b.setLow(d, s.bounds.min_m[d]);
    b.setHigh(d, s.bounds.max_m[d]);
  }
  space->setBounds(b);
  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker([&](const ob::State* st) {
    const auto* v = st->as<ob::RealVectorStateSpace::StateType>();
    return map.isFree(swarm::Vec3(v->values[0], v->values[1], v->values[2]), d_safe);
  });
  si->setup();
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  ob::ScopedState<> start(space), goal(space);
  start[0] = 1;
  start[1] = 1;
  start[2] = 1;
  goal[0] = 59;
  goal[1] = 59;
  goal[2] = 11;
  pdef->setStartAndGoalStates(start, goal);
  ompl::geometric::PRM prm(si);
  prm.setMaxNearestNeighbors(s.roadmap.k_neighbours);
  prm.setProblemDefinition(pdef);
  prm.setup();
  const auto t0 = Clock::now();
  prm.growRoadmap(ob::PlannerTerminationCondition(
      [&] { return prm.milestoneCount() >= static_cast<unsigned>(n); }));
  const double ms = msSince(t0);
  *edges = prm.edgeCount();
  return ms;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"swarm_bench_core: roadmap, plan and conflict-check speed against baselines"};
  std::vector<int> sizes = {1000, 5000, 20000};
  app.add_option("--sizes", sizes, "roadmap sizes");
  CLI11_PARSE(app, argc, argv);
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  ompl::RNG::setSeed(7);  // before any OMPL object that owns an RNG
  nlohmann::json out;
  nlohmann::json roadmaps = nlohmann::json::array();
  for (int n : sizes) {
    const swarm::config::Scenario s = benchWorld(n);
    const swarm::env::ClearanceMap map(s.obstacles, s.obstacle_point_spacing_m);
    const double d_safe = swarm::env::safetyDistance(s.limits);
    auto t0 = Clock::now();
    const auto ours = swarm::roadmap::buildRoadmap(s.bounds, map, d_safe, s.roadmap, 1);
    const double ours_ms = msSince(t0);
    t0 = Clock::now();
    const auto ours2 = swarm::roadmap::buildRoadmap(s.bounds, map, d_safe, s.roadmap, 2);
    const double ours2_ms = msSince(t0);
    std::size_t ompl_edges = 0;
    const double ompl_ms = omplRoadmapMs(s, map, d_safe, n, &ompl_edges);
    roadmaps.push_back({{"milestones", n},
                        {"obstacle_points", map.points().size()},
                        {"ours_ms", ours_ms},
                        {"ours_2_threads_ms", ours2_ms},
                        {"ours_edges", ours.edges.size()},
                        {"digest_equal_across_threads", ours.digest() == ours2.digest()},
                        {"ompl_prm_ms", ompl_ms},
                        {"ompl_edges", ompl_edges},
                        {"ompl_over_ours", ompl_ms / ours_ms},
                        {"ompl_over_ours_2_threads", ompl_ms / ours2_ms}});
  }
  out["roadmap_build"] = roadmaps;

  // Plan per vehicle at 5k milestones.
  const swarm::config::Scenario s = benchWorld(5000);
  const swarm::plan::World world(s, 2);
  const swarm::plan::PlanOptions po = swarm::plan::planOptionsFor(s);
  swarm::SeededRng rng(99);
  std::vector<double> plan_ms, query_ms;
  std::vector<swarm::spline::BSpline> trajectories;
  while (trajectories.size() < 64) {
    const swarm::Vec3 a(rng.uniform(1, 59), rng.uniform(1, 59), rng.uniform(1, 11));
    const swarm::Vec3 b(rng.uniform(1, 59), rng.uniform(1, 59), rng.uniform(1, 11));
    if (!world.map().isFree(a, world.safetyDistance()) ||
        !world.map().isFree(b, world.safetyDistance()))
      continue;
    auto t0 = Clock::now();
    const auto q = swarm::roadmap::queryPath(world.roadmap(), world.nodeIndex(), world.map(),
                                             world.safetyDistance(), a, b, po.query);
    query_ms.push_back(msSince(t0));
    t0 = Clock::now();
    const auto p = swarm::plan::planVehicle(world, a, b, po);
    plan_ms.push_back(msSince(t0));
    if (p.status == swarm::PlanStatus::kOk) trajectories.push_back(*p.spline);
  }
  out["plan_5k"] = {{"queries", plan_ms.size()},
                    {"median_plan_ms", median(plan_ms)},
                    {"median_query_only_ms", median(query_ms)}};

  // All pairs of 64 trajectories: bound-driven steps against a fixed 1 ms sampler.
  std::vector<swarm::conflict::TimedCurve> timed;
  for (std::size_t i = 0; i < trajectories.size(); ++i) {
    timed.push_back(swarm::conflict::makeTimedCurve(trajectories[i], 0.0));
  }
  auto t0 = Clock::now();
  int conflicts = 0;
  for (std::size_t i = 0; i < timed.size(); ++i) {
    for (std::size_t j = i + 1; j < timed.size(); ++j) {
      conflicts +=
          swarm::conflict::checkSeparation(timed[i], timed[j], s.separation_m).inConflict();
    }
  }
  const double ours_ms = msSince(t0);
  t0 = Clock::now();
  int naive_conflicts = 0;
  for (std::size_t i = 0; i < timed.size(); ++i) {
    for (std::size_t j = i + 1; j < timed.size(); ++j) {
      const double end = std::max(timed[i].endTime(), timed[j].endTime());
      for (double t = 0.0; t <= end; t += 1e-3) {
        if ((timed[i].positionAt(t) - timed[j].positionAt(t)).norm() < s.separation_m) {
          ++naive_conflicts;
          break;
        }
      }
    }
  }
  const double naive_ms = msSince(t0);
  out["conflict_check_64"] = {{"pairs", timed.size() * (timed.size() - 1) / 2},
                              {"ours_ms", ours_ms},
                              {"conflicts", conflicts},
                              {"fixed_1ms_sampler_ms", naive_ms},
                              {"fixed_sampler_conflicts", naive_conflicts},
                              {"sampler_over_ours", naive_ms / ours_ms}};
  out["conflict_check_64"].update(firstConflictBoxesAgainstGlobalBound(timed, s.separation_m));
  // A swarm's case: 64 vehicles in an 8 x 8 grid of lanes 1.5 m apart cross 30 m to a grid of
  // goals, launched 0-30 s apart; each waits at its start and hovers at its goal beside its
  // neighbours (what the negotiation checks over and over).
  std::vector<swarm::spline::BSpline> lanes;
  std::vector<double> launches;
  for (int i = 0; i < 8; ++i) {
    for (int j = 0; j < 8; ++j) {
      const swarm::Vec3 from(2.0, 2.0 + 1.5 * i, 1.0 + 1.5 * j);
      const swarm::Vec3 to(32.0, 2.0 + 1.5 * ((i + 3) % 8), 1.0 + 1.5 * ((j + 5) % 8));
      lanes.push_back(*swarm::spline::fitTimedSpline({from, (from + to) / 2.0, to}, {}));
      launches.push_back(rng.uniform(0.0, 30.0));
    }
  }
  std::vector<swarm::conflict::TimedCurve> grid;
  for (std::size_t i = 0; i < lanes.size(); ++i) {
    grid.push_back(swarm::conflict::makeTimedCurve(lanes[i], launches[i]));
  }
  out["conflict_check_grid64"] = {{"pairs", grid.size() * (grid.size() - 1) / 2}};
  out["conflict_check_grid64"].update(firstConflictBoxesAgainstGlobalBound(grid, s.separation_m));
  std::cout << out.dump(2) << std::endl;
  return 0;
}
