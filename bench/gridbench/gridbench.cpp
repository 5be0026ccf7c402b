/// swarm_gridbench: runs a grid planner over a MovingAI 3D scenario file and prints JSON with
/// the error against the published optimal costs, timing and expansions (issue 5).

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "swarm/cli/runtime.h"
#include "swarm/grid/dynamic_jps.h"
#include "swarm/grid/movingai.h"
#include "swarm/grid/search.h"
#include "swarm/grid/tdc_jps.h"

namespace {

using swarm::grid::SearchResult;

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

SearchResult runPlanner(const std::string& planner, const swarm::grid::OccupancyGrid& grid,
                        const swarm::grid::MovingAiInstance& m,
                        const swarm::grid::JpsOptions& jps_options) {
  using namespace swarm::grid;
  if (planner == "astar") return astar(grid, m.start, m.goal);
  if (planner == "dijkstra") return astar(grid, m.start, m.goal, dijkstraPriority());
  if (planner == "jps") return jps(grid, m.start, m.goal, jps_options);
  if (planner == "dynamic_jps") {
    DynamicJpsOptions o;
    o.jps = jps_options;
    return jps(grid, m.start, m.goal, jps_options, adaptivePriority(o));
  }
  if (planner == "tdc_jps") {
    TdcJpsOptions o;
    o.jps = jps_options;
    return tdcJpsSearch(grid, m.start, m.goal, o);
  }
  throw std::invalid_argument("unknown planner '" + planner +
                              "' (astar|dijkstra|jps|dynamic_jps|tdc_jps)");
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Grid planners on the MovingAI 3D benchmark"};
  std::string map_path, scen_path, planner = "astar";
  std::size_t limit = 0, stride = 1;
  std::string baseline;
  swarm::grid::JpsOptions jps_options;
  app.add_option("--map", map_path, ".3dmap file")->required();
  app.add_option("--scen", scen_path, ".3dmap.3dscen file")->required();
  app.add_option("--planner", planner,
                 "astar | dijkstra | jps | dynamic_jps | tdc_jps (search stage)");
  app.add_option("--limit", limit, "run at most this many instances (0: all)");
  app.add_option("--stride", stride, "run every stride-th instance")->check(CLI::PositiveNumber);
  app.add_option("--jump-steps", jps_options.max_jump_steps, "JPS axial jump bound, moves");
  app.add_option("--planar-steps", jps_options.max_planar_jump_steps,
                 "JPS planar-diagonal jump bound, moves");
  app.add_option("--volumetric-steps", jps_options.max_volumetric_jump_steps,
                 "JPS volumetric-diagonal jump bound, moves");
  app.add_option("--baseline", baseline,
                 "also run this planner on every instance, interleaved, and report time and "
                 "expansion ratios planner/baseline from the same run");
  CLI11_PARSE(app, argc, argv);
  return swarm::cli::runGuarded("swarm_gridbench", [&]() -> int {
    const auto grid = swarm::grid::loadMovingAiMap(map_path);
    const auto instances = swarm::grid::loadMovingAiScenarios(scen_path);
    std::size_t run = 0, solved = 0;
    double max_err = 0.0, sum_err = 0.0, total_ms = 0.0, total_exp = 0.0;
    std::vector<double> times_ms, expansions;
    double base_total_ms = 0.0, base_total_exp = 0.0, base_max_err = 0.0;
    std::size_t base_solved = 0;
    std::vector<double> base_times_ms;
    for (std::size_t i = 0; i < instances.size() && (limit == 0 || run < limit); i += stride) {
      const auto& m = instances[i];
      const auto t0 = std::chrono::steady_clock::now();
      const SearchResult r = runPlanner(planner, grid, m, jps_options);
      const auto t1 = std::chrono::steady_clock::now();
      const double ms = std::chrono::duration<double, std::milli>(t1 - t0).count();
      if (!baseline.empty()) {
        const auto b0 = std::chrono::steady_clock::now();
        const SearchResult b = runPlanner(baseline, grid, m, jps_options);
        const auto b1 = std::chrono::steady_clock::now();
        const double bms = std::chrono::duration<double, std::milli>(b1 - b0).count();
        base_times_ms.push_back(bms);
        base_total_ms += bms;
        base_total_exp += static_cast<double>(b.expansions);
        if (b.status == swarm::PlanStatus::kOk) {
          ++base_solved;
          base_max_err = std::max(base_max_err, std::abs(b.cost - m.optimal_cost));
        }
      }
      ++run;
      times_ms.push_back(ms);
      expansions.push_back(static_cast<double>(r.expansions));
      total_ms += ms;
      total_exp += static_cast<double>(r.expansions);
      if (r.status != swarm::PlanStatus::kOk) continue;
      ++solved;
      const double err = std::abs(r.cost - m.optimal_cost);
      max_err = std::max(max_err, err);
      sum_err += err;
    }
    nlohmann::json out;
    out["map"] = map_path;
    out["planner"] = planner;
    out["instances"] = run;
    out["solved"] = solved;
    out["max_abs_error"] = max_err;
    out["mean_abs_error"] = solved > 0 ? sum_err / static_cast<double>(solved) : 0.0;
    out["median_time_ms"] = median(times_ms);
    out["median_expansions"] = median(expansions);
    out["total_time_ms"] = total_ms;
    out["us_per_expansion"] = total_exp > 0 ? 1000.0 * total_ms / total_exp : 0.0;
    if (planner != "astar" && planner != "dijkstra") {
      out["jump_bounds"] = {jps_options.max_jump_steps, jps_options.max_planar_jump_steps,
                            jps_options.max_volumetric_jump_steps};
    }
    if (!baseline.empty()) {
      out["baseline"] = {
          {"planner", baseline},
          {"solved", base_solved},
          {"max_abs_error", base_max_err},
          {"median_time_ms", median(base_times_ms)},
          {"total_time_ms", base_total_ms},
          {"us_per_expansion", base_total_exp > 0 ? 1000.0 * base_total_ms / base_total_exp : 0.0}};
      out["total_time_ratio"] = base_total_ms > 0 ? total_ms / base_total_ms : 0.0;
      out["median_time_ratio"] =
          median(base_times_ms) > 0 ? median(times_ms) / median(base_times_ms) : 0.0;
      out["expansion_ratio"] = base_total_exp > 0 ? total_exp / base_total_exp : 0.0;
    }
    std::cout << out.dump(2) << "\n";
    return 0;
  });
}
