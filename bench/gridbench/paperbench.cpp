/// swarm_paperbench: regenerates, on maps built like the papers' (dynamic-JPS forest;
/// TDC-JPS 2D 60×50, 120×120 with the paper's start/goal and random ones, 3D 20×20×10,
/// 30×30×15), the comparison of A*, JPS, dynamic JPS (search, and replanning from a motion
/// state) and TDC-JPS — nodes, time, path length, maximum turning angle, minimum obstacle
/// distance — plus the open-3D jump-bound sweep and MCTS's success rate and time against the
/// risk grid's size (the MDP paper: solved up to 10×10, failed at 15×15) and DWA against risk
/// Dijkstra and risk A* on its 15×15 grid world (path length, clearance). Prints JSON, or
/// Markdown tables with --markdown. Timing is measured here, at the benchmark boundary, never
/// inside the planners.

#include <CLI/CLI.hpp>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "swarm/cli/runtime.h"
#include "swarm/core/random.h"
#include "swarm/grid/distance_field.h"
#include "swarm/grid/dwa.h"
#include "swarm/grid/dynamic_jps.h"
#include "swarm/grid/mcts.h"
#include "swarm/grid/moves.h"
#include "swarm/grid/path_utils.h"
#include "swarm/grid/risk_map.h"
#include "swarm/grid/search.h"
#include "swarm/grid/tdc_jps.h"

namespace {

using namespace swarm;
using namespace swarm::grid;

constexpr double kRadToDeg = 57.29577951308232;

double nowMs() {
  return std::chrono::duration<double, std::milli>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

/// A benchmark map and its queries.
struct BenchMap {
  std::string name;
  std::string built_like;
  OccupancyGrid grid;
  std::vector<std::pair<Voxel, Voxel>> queries;
};

/// Random free start/goal pairs at least min_sep voxels (octile) apart, fixed seed.
std::vector<std::pair<Voxel, Voxel>> randomQueries(const OccupancyGrid& g, int count,
                                                   double min_sep, std::uint64_t seed) {
  SeededRng rng(seed);
  std::vector<std::pair<Voxel, Voxel>> out;
  auto pick = [&] {
    return Voxel{static_cast<int>(rng.uniform01() * g.nx()),
                 static_cast<int>(rng.uniform01() * g.ny()),
                 static_cast<int>(rng.uniform01() * g.nz())};
  };
  for (int tries = 0; static_cast<int>(out.size()) < count && tries < 100000; ++tries) {
    const Voxel s = pick(), t = pick();
    if (g.blocked(s) || g.blocked(t) || octileDistance(s, t) < min_sep) continue;
    if (astar(g, s, t).status != PlanStatus::kOk) continue;
    out.emplace_back(s, t);
  }
  return out;
}

/// The dynamic-JPS paper's forest: 0.5 m voxels over a 50 m horizon, trees as vertical
/// cylinders of radius 0.2–0.5 m covering `cover` of the ground, inflated by d_safe.
BenchMap forest(double cover, int queries, std::uint64_t seed) {
  BenchMap m;
  m.name = "forest " + std::to_string(static_cast<int>(cover * 100)) + "% (50 m, 0.5 m)";
  m.built_like = "dynamic-JPS forest";
  Bounds b;
  b.min_m = Vec3(0, 0, 0);
  b.max_m = Vec3(50, 50, 0.5);
  SeededRng rng(seed);
  std::vector<env::Shape> trees;
  double area = 0.0;
  while (area < cover * 50.0 * 50.0) {
    env::Cylinder c;
    c.radius_m = rng.uniform(0.2, 0.5);
    c.base_center_m = Vec3(rng.uniform(0, 50), rng.uniform(0, 50), 0.0);
    c.height_m = 0.5;
    area += 3.14159265358979 * c.radius_m * c.radius_m;
    trees.push_back(c);
  }
  m.grid = OccupancyGrid::fromShapes(b, trees, 0.5, 0.1);
  m.queries = randomQueries(m.grid, queries, 60.0, seed + 1);
  return m;
}

/// TDC-JPS-style map: nx×ny×nz cells of 1 m with random axis-aligned blocks (2D) or
/// ground-standing columns (3D) until `fill` of the cells are blocked.
BenchMap blocks(int nx, int ny, int nz, double fill, int queries, std::uint64_t seed) {
  BenchMap m;
  m.name = std::to_string(nx) + "x" + std::to_string(ny) +
           (nz > 1 ? "x" + std::to_string(nz) : "") + " blocks " +
           std::to_string(static_cast<int>(fill * 100)) + "%";
  m.built_like = nz > 1 ? "TDC-JPS 3D" : "TDC-JPS 2D";
  m.grid = OccupancyGrid(nx, ny, nz, 1.0);
  SeededRng rng(seed);
  while (static_cast<double>(m.grid.blockedCount()) <
         fill * static_cast<double>(m.grid.voxelCount())) {
    const int w = 1 + static_cast<int>(rng.uniform01() * 4),
              h = 1 + static_cast<int>(rng.uniform01() * 4);
    const int x0 = static_cast<int>(rng.uniform01() * nx),
              y0 = static_cast<int>(rng.uniform01() * ny);
    const int top = nz > 1 ? 1 + static_cast<int>(rng.uniform01() * nz) : 1;
    for (int z = 0; z < top; ++z) {
      for (int y = y0; y < std::min(ny, y0 + h); ++y) {
        for (int x = x0; x < std::min(nx, x0 + w); ++x) m.grid.setBlocked(Voxel{x, y, z}, true);
      }
    }
  }
  m.queries = randomQueries(m.grid, queries, 0.6 * std::max(nx, ny), seed + 1);
  return m;
}

/// The map with the single query s → t (both made free), as the TDC-JPS paper's 2D tables run.
BenchMap paperQuery(BenchMap m, const Voxel& s, const Voxel& t) {
  m.grid.setBlocked(s, false);
  m.grid.setBlocked(t, false);
  m.name += " paper query (" + std::to_string(s.x) + "," + std::to_string(s.y) + ")→(" +
            std::to_string(t.x) + "," + std::to_string(t.y) + ")";
  m.queries.clear();
  if (astar(m.grid, s, t).status == PlanStatus::kOk) m.queries.emplace_back(s, t);
  return m;
}

/// Figures of one planner over one map, averaged over the queries it solved.
struct Row {
  std::string planner;
  std::size_t solved = 0;
  double nodes = 0, time_ms = 0, length_m = 0, max_turn_deg = 0, min_dist_m = 0;
  double search_ms = 0;   ///< the search stage alone (TDC-JPS: without reconstruction/smoothing)
  double cost_ratio = 0;  ///< path length / A* turning-point path length
};

nlohmann::json toJson(const Row& r) {
  return {{"planner", r.planner},
          {"solved", r.solved},
          {"mean_nodes", r.nodes},
          {"mean_time_ms", r.time_ms},
          {"mean_length_m", r.length_m},
          {"mean_max_turn_deg", r.max_turn_deg},
          {"mean_min_obstacle_distance_m", r.min_dist_m},
          {"length_vs_astar", r.cost_ratio}};
}

/// Runs every planner on every query, the planners interleaved per query (and each repeated,
/// best time kept) so machine noise hits them alike.
std::vector<Row> runMap(const BenchMap& m, int repeats) {
  const DistanceField field(m.grid);
  const std::vector<std::string> planners = {"astar", "jps", "dynamic_jps", "dynamic_jps_replan",
                                             "tdc_jps"};
  std::vector<Row> rows(planners.size());
  for (std::size_t pi = 0; pi < planners.size(); ++pi) rows[pi].planner = planners[pi];
  for (std::size_t qi = 0; qi < m.queries.size(); ++qi) {
    const auto& [s, t] = m.queries[qi];
    const Vec3 sw = m.grid.center(s), tw = m.grid.center(t);
    double astar_len = 0.0;
    for (std::size_t pi = 0; pi < planners.size(); ++pi) {
      const std::string& p = planners[pi];
      Row& row = rows[pi];
      std::vector<Vec3> path;
      std::size_t nodes = 0;
      bool ok = false;
      double best_ms = 1e300, best_search_ms = 1e300;
      for (int rep = 0; rep < repeats; ++rep) {
        if (p == "tdc_jps") {
          const double t_search = nowMs();
          tdcJpsSearch(m.grid, s, t, TdcJpsOptions{});
          best_search_ms = std::min(best_search_ms, nowMs() - t_search);
        }
        const double t0 = nowMs();
        if (p == "tdc_jps") {
          const TdcJpsResult r = tdcJps(m.grid, sw, tw);
          ok = r.search.status == PlanStatus::kOk;
          nodes = r.search.expansions;
          path = r.smoothed_m;
        } else if (p == "dynamic_jps_replan") {
          // Replanning under way: 2 m/s towards the goal, no previous path (reference = JPS's).
          const DynamicReplan r =
              replanDynamicJps(m.grid, motionStateFrom(sw, (tw - sw).normalized() * 2.0), tw, {});
          ok = r.search.status == PlanStatus::kOk;
          nodes = r.search.expansions;
          path = r.waypoints_m;
        } else {
          SearchResult r = p == "astar" ? astar(m.grid, s, t)
                           : p == "jps" ? jps(m.grid, s, t)
                                        : jps(m.grid, s, t, {}, adaptivePriority({}));
          ok = r.status == PlanStatus::kOk;
          nodes = r.expansions;
          if (ok) path = toWorld(m.grid, turningPoints(r.path), sw, tw);
        }
        best_ms = std::min(best_ms, nowMs() - t0);
        if (p != "tdc_jps") best_search_ms = best_ms;
      }
      if (!ok) continue;
      ++row.solved;
      const double len = pathLength(path);
      if (p == "astar") astar_len = len;
      row.nodes += static_cast<double>(nodes);
      row.time_ms += best_ms;
      row.search_ms += best_search_ms;
      row.length_m += len;
      row.max_turn_deg += maxTurningAngle(path) * kRadToDeg;
      row.min_dist_m += minClearance(field, path, m.grid.voxelSize());
      row.cost_ratio += astar_len > 0 ? len / astar_len : 1.0;
    }
  }
  for (Row& row : rows) {
    const double n = std::max<std::size_t>(1, row.solved);
    row.nodes /= n;
    row.time_ms /= n;
    row.search_ms /= n;
    row.length_m /= n;
    row.max_turn_deg /= n;
    row.min_dist_m /= n;
    row.cost_ratio /= n;
  }
  return rows;
}

/// Open 3D space: empty cube, A* against JPS with several jump bounds, interleaved per query.
nlohmann::json openSweep(int n, int queries, int repeats) {
  OccupancyGrid g(n, n, n, 1.0);
  const auto q = randomQueries(g, queries, 0.5 * n, 99);
  // (axial, planar, volumetric) bounds; 1<<20 stands for unbounded. Entry 0 is A*.
  const std::vector<std::array<int, 3>> bounds = {
      {0, 0, 0},  {4, 4, 4},   {16, 16, 16}, {32, 32, 32},    {1 << 20, 1 << 20, 1 << 20},
      {64, 8, 1}, {64, 16, 2}, {32, 8, 2},   {1 << 20, 16, 1}};
  std::vector<double> ms(bounds.size(), 0.0), nodes(bounds.size(), 0.0);
  for (const auto& [s, t] : q) {
    for (std::size_t k = 0; k < bounds.size(); ++k) {
      JpsOptions o;
      o.max_jump_steps = std::max(1, bounds[k][0]);
      o.max_planar_jump_steps = std::max(1, bounds[k][1]);
      o.max_volumetric_jump_steps = std::max(1, bounds[k][2]);
      double best = 1e300;
      std::size_t e = 0;
      for (int r = 0; r < repeats; ++r) {
        const double t0 = nowMs();
        e = (k == 0 ? astar(g, s, t) : jps(g, s, t, o)).expansions;
        best = std::min(best, nowMs() - t0);
      }
      ms[k] += best / static_cast<double>(q.size());
      nodes[k] += static_cast<double>(e) / static_cast<double>(q.size());
    }
  }
  nlohmann::json out;
  out["map"] = "empty " + std::to_string(n) + "^3";
  out["queries"] = q.size();
  out["astar"] = {{"mean_time_ms", ms[0]}, {"mean_nodes", nodes[0]}};
  for (std::size_t k = 1; k < bounds.size(); ++k) {
    out["jps"].push_back({{"bounds", bounds[k]},
                          {"mean_time_ms", ms[k]},
                          {"mean_nodes", nodes[k]},
                          {"time_vs_astar", ms[k] / ms[0]}});
  }
  return out;
}

/// MCTS on N×N risk grids (the MDP paper's setting: 8 moves, start lower left, goal upper right,
/// random obstacles): success rate (goal reached), how often its path is optimal (equal to
/// Dijkstra's risk cost), the mean cost ratio and time; risk A* timed on the same maps.
nlohmann::json mctsSweep(const std::vector<int>& sizes, int maps, std::uint64_t seed) {
  nlohmann::json out;
  for (int n : sizes) {
    int solved = 0, optimal = 0, tried = 0;
    double mcts_ms = 0.0, astar_ms = 0.0, ratio = 0.0, nodes = 0.0;
    for (int k = 0; k < maps; ++k) {
      SeededRng rng(seed + 1000 * static_cast<std::uint64_t>(n) + static_cast<std::uint64_t>(k));
      OccupancyGrid g(n, n, 1, 1.0);
      while (static_cast<double>(g.blockedCount()) < 0.15 * n * n) {
        const int x = static_cast<int>(rng.uniform01() * n),
                  y = static_cast<int>(rng.uniform01() * n);
        g.setBlocked(Voxel{x, y, 0}, true);
      }
      const Voxel s{0, 0, 0}, t{n - 1, n - 1, 0};
      g.setBlocked(s, false);
      g.setBlocked(t, false);
      const DistanceField field(g);
      const RiskMap risk(g, field, RiskMapOptions{});
      const SearchResult best = riskSearch(g, risk, s, t, false);
      if (best.status != PlanStatus::kOk) continue;
      ++tried;
      double t0 = nowMs();
      const SearchResult a = riskSearch(g, risk, s, t, true);
      astar_ms += nowMs() - t0;
      t0 = nowMs();
      const SearchResult m = mctsPlan(g, risk, s, t, MctsOptions{});
      mcts_ms += nowMs() - t0;
      nodes += static_cast<double>(m.expansions);
      if (m.status != PlanStatus::kOk || a.status != PlanStatus::kOk) continue;
      ++solved;
      const double c = riskPathCost(g, risk, m.path);
      ratio += c / best.cost;
      if (c <= best.cost * (1.0 + 1e-9)) ++optimal;
    }
    const double d = std::max(1, tried);
    out.push_back({{"size", n},
                   {"maps", tried},
                   {"solved", solved},
                   {"optimal", optimal},
                   {"mean_cost_vs_dijkstra", solved > 0 ? ratio / solved : 0.0},
                   {"mean_mcts_ms", mcts_ms / d},
                   {"mean_mcts_tree_nodes", nodes / d},
                   {"mean_risk_astar_ms", astar_ms / d}});
  }
  return out;
}

/// The MDP paper's comparison of DWA with Dijkstra and A* on its risk grid world (§VII: 15 × 15
/// cells of 1 m, start lower left, goal upper right, path lengths 21.55 / 22.73 / 20.15 m at
/// cost-to-goal gain 5): `maps` random maps of n × n cells with 15 % blocked columns, three
/// layers high so the vehicle's layer keeps 2 m from the floor and ceiling (outside counts as
/// blocked). Risk Dijkstra and risk A* search the cells; DWA (dwaStep, G = α·cost_to_goal +
/// β·clearance + γ·vel over its dynamic window) flies from rest, heading at the goal, either
/// straight at the goal (the paper's use) or at a point 1 m ahead on risk A*'s path
/// (lookaheadPoint), for α = 1 and α = 5, until within 0.3 m of the goal or max_decisions; the
/// path follower also with r_s = 0.5 m (the paper gives no r_s; DwaOptions' default is 1 m).
nlohmann::json dwaSweep(int n, int maps, int max_decisions, std::uint64_t seed) {
  struct Acc {
    std::string planner;
    double alpha = 0.0;
    bool follows_path = false;
    double r_s_m = DwaOptions{}.r_s_m;
    int reached = 0;
    double length_m = 0, length_ratio = 0, min_dist_m = 0, ms = 0, decisions = 0;
  };
  std::vector<Acc> acc = {{"risk_dijkstra"}, {"risk_astar"}};
  for (double r_s : {DwaOptions{}.r_s_m, 0.5}) {
    for (double alpha : {1.0, 5.0}) {
      for (bool follows : {false, true}) {
        if (follows || r_s == DwaOptions{}.r_s_m) {
          acc.push_back({follows ? "dwa (A* path)" : "dwa (goal)", alpha, follows, r_s});
        }
      }
    }
  }
  int tried = 0;
  for (int k = 0; k < maps; ++k) {
    SeededRng rng(seed + static_cast<std::uint64_t>(k));
    OccupancyGrid g(n, n, 3, 1.0);
    int blocked = 0;
    while (blocked < 0.15 * n * n) {
      const int x = static_cast<int>(rng.uniform01() * n),
                y = static_cast<int>(rng.uniform01() * n);
      if (g.blocked(Voxel{x, y, 1})) continue;
      for (int z = 0; z < 3; ++z) g.setBlocked(Voxel{x, y, z}, true);
      ++blocked;
    }
    const Voxel s{0, 0, 1}, t{n - 1, n - 1, 1};
    for (int z = 0; z < 3; ++z) {
      g.setBlocked(Voxel{s.x, s.y, z}, false);
      g.setBlocked(Voxel{t.x, t.y, z}, false);
    }
    const DistanceField field(g);
    const RiskMap risk(g, field, RiskMapOptions{});
    const Vec3 sw = g.center(s), tw = g.center(t);
    double t0 = nowMs();
    const SearchResult dijkstra = riskSearch(g, risk, s, t, false);
    const double dijkstra_ms = nowMs() - t0;
    if (dijkstra.status != PlanStatus::kOk) continue;
    ++tried;
    t0 = nowMs();
    const SearchResult astar_r = riskSearch(g, risk, s, t, true);
    const double astar_ms = nowMs() - t0;
    const std::vector<Vec3> dijkstra_path = toWorld(g, dijkstra.path, sw, tw);
    const std::vector<Vec3> astar_path = toWorld(g, astar_r.path, sw, tw);
    const double dijkstra_len = pathLength(dijkstra_path);
    for (Acc& a : acc) {
      if (a.planner == "risk_dijkstra" || a.planner == "risk_astar") {
        const bool is_dijkstra = a.planner == "risk_dijkstra";
        const std::vector<Vec3>& path = is_dijkstra ? dijkstra_path : astar_path;
        ++a.reached;
        a.length_m += pathLength(path);
        a.length_ratio += pathLength(path) / dijkstra_len;
        a.min_dist_m += minClearance(field, path, g.voxelSize());
        a.ms += is_dijkstra ? dijkstra_ms : astar_ms;
        continue;
      }
      DwaOptions o;
      o.alpha = a.alpha;
      o.r_s_m = a.r_s_m;
      DwaState st;
      st.position_m = sw;
      st.yaw_rad = std::atan2(tw.y() - sw.y(), tw.x() - sw.x());
      double length = 0.0, closest = field.interpolate(sw);
      int d = 0;
      const double start_ms = nowMs();
      for (; d < max_decisions && (st.position_m - tw).norm() > 0.3; ++d) {
        const Vec3 aim = a.follows_path ? lookaheadPoint(astar_path, st.position_m, 1.0) : tw;
        const DwaCommand c = dwaStep(st, aim, field, risk, o);
        const DwaState next = dwaPropagate(st, c.v_mps, c.omega_radps, o.dt_s);
        length += (next.position_m - st.position_m).norm();
        closest = std::min(closest, field.interpolate(next.position_m));
        st = next;
      }
      const double run_ms = nowMs() - start_ms;
      if ((st.position_m - tw).norm() > 0.3) continue;
      ++a.reached;
      a.length_m += length;
      a.length_ratio += length / dijkstra_len;
      a.min_dist_m += closest;
      a.ms += run_ms;
      a.decisions += d;
    }
  }
  nlohmann::json out;
  out["size"] = n;
  out["maps"] = tried;
  for (const Acc& a : acc) {
    const double r = std::max(1, a.reached);
    out["planners"].push_back({{"planner", a.planner},
                               {"alpha", a.alpha},
                               {"r_s_m", a.r_s_m},
                               {"reached", a.reached},
                               {"mean_length_m", a.length_m / r},
                               {"mean_length_vs_dijkstra", a.length_ratio / r},
                               {"mean_min_obstacle_distance_m", a.min_dist_m / r},
                               {"mean_ms", a.ms / r},
                               {"mean_decisions", a.decisions / r}});
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Paper-style grid planner comparison (issue 5)"};
  int queries = 40, repeats = 5;
  bool markdown = false;
  app.add_option("--queries", queries, "start/goal pairs per map");
  app.add_option("--repeats", repeats, "timing repeats per query (best is kept)");
  int mcts_maps = 20;
  app.add_flag("--markdown", markdown, "print Markdown tables instead of JSON");
  app.add_option("--mcts-maps", mcts_maps, "random risk maps per size in the MCTS sweep");
  CLI11_PARSE(app, argc, argv);
  return swarm::cli::runGuarded("swarm_paperbench", [&]() -> int {
    std::vector<BenchMap> maps;
    for (double c : {0.05, 0.10, 0.15}) maps.push_back(forest(c, queries, 11));
    maps.push_back(blocks(60, 50, 1, 0.25, queries, 21));
    maps.push_back(paperQuery(blocks(60, 50, 1, 0.25, 0, 21), Voxel{4, 4, 0}, Voxel{57, 47, 0}));
    maps.push_back(blocks(120, 120, 1, 0.25, queries, 22));
    maps.push_back(paperQuery(blocks(120, 120, 1, 0.25, 0, 22), Voxel{4, 4, 0}, Voxel{117, 97, 0}));
    maps.push_back(blocks(20, 20, 10, 0.15, queries, 23));
    maps.push_back(blocks(30, 30, 15, 0.15, queries, 24));
    nlohmann::json out;
    for (const BenchMap& m : maps) {
      const std::vector<Row> rows = runMap(m, repeats);
      nlohmann::json jm;
      jm["map"] = m.name;
      jm["built_like"] = m.built_like;
      jm["queries"] = m.queries.size();
      jm["blocked_share"] =
          static_cast<double>(m.grid.blockedCount()) / static_cast<double>(m.grid.voxelCount());
      for (const Row& r : rows) jm["planners"].push_back(toJson(r));
      if (markdown) {
        std::cout
            << "\n#### " << m.name << " (" << m.built_like << ", " << m.queries.size()
            << " queries)\n\n| planner | nodes | nodes vs A* | search ms | search vs A* | total ms "
               "| length m | length vs A* | max turn ° | min obstacle dist m |\n"
               "|---|---|---|---|---|---|---|---|---|---|\n";
        for (const Row& r : rows) {
          std::printf("| %s | %.1f | %.3f | %.3f | %.3f | %.3f | %.2f | %.3f | %.1f | %.2f |\n",
                      r.planner.c_str(), r.nodes, r.nodes / rows[0].nodes, r.search_ms,
                      r.search_ms / rows[0].search_ms, r.time_ms, r.length_m, r.cost_ratio,
                      r.max_turn_deg, r.min_dist_m);
        }
      }
      out["maps"].push_back(jm);
    }
    out["mcts"] = mctsSweep({5, 10, 15, 20, 25, 30}, mcts_maps, 31);
    if (markdown) {
      std::cout << "\n#### MCTS against grid size (" << mcts_maps
                << " random maps per size, 15 % blocked)\n\n| size | maps | goal reached | "
                   "optimal | cost vs Dijkstra | MCTS ms | MCTS tree nodes | risk A* ms |\n"
                   "|---|---|---|---|---|---|---|---|\n";
      for (const auto& r : out["mcts"]) {
        std::printf("| %dx%d | %d | %d | %d | %.3f | %.1f | %.0f | %.3f |\n", r["size"].get<int>(),
                    r["size"].get<int>(), r["maps"].get<int>(), r["solved"].get<int>(),
                    r["optimal"].get<int>(), r["mean_cost_vs_dijkstra"].get<double>(),
                    r["mean_mcts_ms"].get<double>(), r["mean_mcts_tree_nodes"].get<double>(),
                    r["mean_risk_astar_ms"].get<double>());
      }
    }
    out["dwa"] = dwaSweep(15, mcts_maps, 3000, 41);
    if (markdown) {
      std::cout
          << "\n#### DWA against risk Dijkstra and risk A*, " << out["dwa"]["size"].get<int>()
          << "x" << out["dwa"]["size"].get<int>() << "x3 columns, 15 % blocked ("
          << out["dwa"]["maps"].get<int>()
          << " maps)\n\n| planner | α (cost_to_goal gain) | r_s m | goal reached | length m | "
             "length vs Dijkstra | min obstacle dist m | ms | DWA decisions |\n"
             "|---|---|---|---|---|---|---|---|---|\n";
      for (const auto& r : out["dwa"]["planners"]) {
        const std::string p = r["planner"].get<std::string>();
        const int reached = r["reached"].get<int>();
        const double len = r["mean_length_m"].get<double>(),
                     ratio = r["mean_length_vs_dijkstra"].get<double>(),
                     dist = r["mean_min_obstacle_distance_m"].get<double>(),
                     ms = r["mean_ms"].get<double>();
        if (p.rfind("dwa", 0) == 0) {
          std::printf("| %s | %.0f | %.1f | %d | %.2f | %.3f | %.2f | %.3f | %.0f |\n", p.c_str(),
                      r["alpha"].get<double>(), r["r_s_m"].get<double>(), reached, len, ratio, dist,
                      ms, r["mean_decisions"].get<double>());
        } else {
          std::printf("| %s | - | - | %d | %.2f | %.3f | %.2f | %.3f | - |\n", p.c_str(), reached,
                      len, ratio, dist, ms);
        }
      }
    }
    out["open_3d"].push_back(openSweep(64, std::max(5, queries / 2), repeats));
    out["open_3d"].push_back(openSweep(128, std::max(3, queries / 4), repeats));
    if (markdown) {
      for (const auto& o : out["open_3d"]) {
        std::cout << "\n#### open 3D, " << o["map"].get<std::string>()
                  << "\n\n| planner | jump bounds (axial, planar, volumetric) | nodes | time ms | "
                     "time vs A* "
                     "|\n|---|---|---|---|---|\n";
        std::printf("| astar | - | %.0f | %.3f | 1.000 |\n", o["astar"]["mean_nodes"].get<double>(),
                    o["astar"]["mean_time_ms"].get<double>());
        for (const auto& j : o["jps"]) {
          const auto b = j["bounds"].get<std::array<int, 3>>();
          std::printf("| jps | %d, %d, %d | %.0f | %.3f | %.3f |\n", b[0], b[1], b[2],
                      j["mean_nodes"].get<double>(), j["mean_time_ms"].get<double>(),
                      j["time_vs_astar"].get<double>());
        }
      }
    } else {
      std::cout << out.dump(2) << "\n";
    }
    return 0;
  });
}
