/// swarm_bench_scale: flies scenarios of growing size as real local swarms (swarm_launch) and
/// prints one JSON object: agreement time, makespan, bytes per trajectory message against the
/// dense equivalent, and state latency from the sender's publish to the monitor's reception
/// (one host, one clock). Not a test: the figures depend on the machine.

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <thread>

#include "swarm/monitor/run_report.h"
#include "swarm/process/child_process.h"

namespace {

/// A report value as the report writes it (null when absent).
nlohmann::json orNull(const std::optional<double>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

/// Median and 95th percentile of publish → reception delays of states, milliseconds.
nlohmann::json stateLatency(const std::string& recording) {
  std::ifstream in(recording);
  std::vector<double> ms;
  std::string line;
  while (std::getline(in, line)) {
    const auto j = nlohmann::json::parse(line, nullptr, false);
    if (j.is_discarded() || j.value("type", "") != "state") continue;
    ms.push_back((j["recv_time_s"].get<double>() - j["time_s"].get<double>()) * 1e3);
  }
  if (ms.empty()) return nullptr;
  std::sort(ms.begin(), ms.end());
  return {{"samples", ms.size()},
          {"median_ms", ms[ms.size() / 2]},
          {"p95_ms", ms[ms.size() * 95 / 100]}};
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"swarm_bench_scale: agreement time and makespan of local swarms of growing size"};
  std::vector<std::string> scenarios = {"corridor5", "swarm16", "swarm32", "swarm64"};
  std::string scenario_dir = "configs/scenarios", out_dir = "out/bench_scale";
  int domain = 60;
  app.add_option("--scenarios", scenarios, "scenario names in --scenario-dir");
  app.add_option("--scenario-dir", scenario_dir, "directory of the scenario files");
  app.add_option("--out", out_dir, "output directory");
  app.add_option("--domain", domain, "first DDS domain id (one per run)");
  CLI11_PARSE(app, argc, argv);
  const std::string bin = swarm::process::executableDir();
  nlohmann::json runs = nlohmann::json::array();
  for (const std::string& name : scenarios) {
    const std::string dir = out_dir + "/" + name;
    std::filesystem::create_directories(dir);
    const auto t0 = std::chrono::steady_clock::now();
    swarm::process::ChildProcess p(
        {bin + "/swarm_launch", scenario_dir + "/" + name + ".yaml", "--out", dir, "--domain",
         std::to_string(domain++), "--plain"},
        swarm::process::ChildOptions{dir + "/launch.out", dir + "/launch.err"});
    std::optional<int> status;
    while (!(status = p.poll())) std::this_thread::sleep_for(std::chrono::milliseconds(200));
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    swarm::monitor::RunReport r;
    try {
      r = swarm::monitor::loadRunReport(dir + "/report.json");
    } catch (const swarm::monitor::RunReportError& e) {
      runs.push_back({{"scenario", name}, {"exit", *status}, {"error", e.what()}});
      continue;
    }
    const double bytes = r.trajectory_bytes_mean;
    runs.push_back({{"scenario", name},
                    {"exit", *status},
                    {"vehicles", r.vehicles},
                    {"arrived", r.arrived},
                    {"collisions", r.collisions},
                    {"separation_violations", r.separation_violations},
                    {"min_separation_m", orNull(r.min_separation_m)},
                    {"agreement_time_s", orNull(r.agreement_time_s)},
                    {"makespan_s", orNull(r.makespan_s)},
                    {"makespan_wall_s", orNull(r.makespan_wall_s)},
                    {"run_wall_s", wall},
                    {"trajectory_messages", r.trajectory_messages},
                    {"trajectory_bytes_mean", bytes},
                    {"dense_equivalent_bytes_mean", r.dense_equivalent_bytes_mean},
                    {"dense_over_ours", bytes > 0 ? r.dense_equivalent_bytes_mean / bytes : 0.0},
                    {"state_latency", stateLatency(dir + "/recording.jsonl")}});
    std::cerr << "swarm_bench_scale: " << name << " done (" << wall << " s)" << std::endl;
  }
  std::cout << nlohmann::json{{"runs", runs}}.dump(2) << std::endl;
  return 0;
}
