/// The negotiation and flight logic of a whole swarm in one process (agent/swarm_simulation.h),
/// against the same swarm on slower loops: how agreement, arrivals and separation hold up as a
/// loaded machine stretches every vehicle's loop period. No middleware: what this measures is
/// the logic; swarm_bench_scale measures real processes over Fast DDS.

#include <CLI/CLI.hpp>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "swarm/agent/swarm_simulation.h"
#include "swarm/config/scenario.h"

namespace {

nlohmann::json toJson(const swarm::agent::SimulationResult& r, int max_loop_ticks,
                      double tick_wall_s) {
  return {{"max_loop_ticks", max_loop_ticks},
          {"max_loop_period_wall_s", max_loop_ticks * tick_wall_s},
          {"vehicles", r.vehicles},
          {"arrived", r.arrived},
          {"agreement_wall_s", r.last_launch_s},
          {"end_wall_s", r.end_s},
          {"min_separation_m", r.min_separation_m},
          {"min_separation_at_wall_s", r.min_separation_at_s},
          {"closest_pair", {r.closest.first.value(), r.closest.second.value()}},
          {"cpu_per_vehicle_s", r.cpu_per_vehicle_s},
          {"failures", r.failures}};
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"In-process swarm negotiation at growing loop periods"};
  std::vector<std::string> scenarios;
  std::vector<int> loop_ticks{1, 10, 20};
  swarm::agent::SimulationOptions options;
  std::string log_dir;
  app.add_option("--scenarios", scenarios, "scenario YAML files")->required();
  app.add_option("--max-loop-ticks", loop_ticks,
                 "largest loop period of a vehicle, in ticks; one run per value (default 1 10 20)");
  app.add_option("--tick-s", options.tick_wall_s, "simulated wall clock step, seconds");
  app.add_option("--seed", options.seed, "seed of the loop periods' draw");
  double latency_ms = 0.0;
  app.add_option("--latency-ms", latency_ms,
                 "every message reaches the others this long after it was sent")
      ->check(CLI::Range(0.0, 10000.0));
  app.add_option("--log-dir", log_dir, "write each run's vehicle log lines here");
  CLI11_PARSE(app, argc, argv);
  options.latency_wall_s = latency_ms / 1000.0;
  nlohmann::json out = nlohmann::json::array();
  try {
    for (const std::string& path : scenarios) {
      const swarm::config::Scenario scenario = swarm::config::loadScenario(path);
      for (const int k : loop_ticks) {
        options.max_loop_ticks = k;
        std::ofstream log_file;
        swarm::agent::LogFn log;
        if (!log_dir.empty()) {
          const std::string log_path =
              log_dir + "/" + scenario.name + "_loop" + std::to_string(k) + ".log";
          log_file.open(log_path);
          if (!log_file) throw std::runtime_error("cannot write the log " + log_path);
          log = [&log_file](const std::string& level, const std::string& line) {
            log_file << level << " " << line << "\n";
          };
        }
        nlohmann::json run =
            toJson(swarm::agent::simulateSwarm(scenario, options, log), k, options.tick_wall_s);
        run["scenario"] = scenario.name;
        run["latency_wall_s"] = options.latency_wall_s;
        std::cerr << run.dump() << "\n";
        out.push_back(std::move(run));
      }
    }
  } catch (const std::exception& e) {
    std::cerr << "swarm_bench_negotiation: " << e.what() << "\n";
    return 1;
  }
  std::cout << out.dump(2) << "\n";
  return 0;
}
