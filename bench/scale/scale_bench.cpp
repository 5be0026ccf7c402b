/// swarm_bench_scale: flies scenarios of growing size as real local swarms (swarm_launch) and
/// prints one JSON object. Per scenario: arrivals, collisions, separation violations, agreement
/// time and makespan (the typed run report); each vehicle's planned duration beside its
/// time-optimal bound T* (from `swarm_agent --plan-only` in the same run); the CPU time of the
/// run's processes; bytes per trajectory message against the dense equivalent; and state
/// latency from the sender's publish to the monitor's reception (one host, one clock). Not a
/// test: the figures depend on the machine.

#include <sys/resource.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <thread>

#include "swarm/config/scenario.h"
#include "swarm/core/plan_status.h"
#include "swarm/monitor/run_report.h"
#include "swarm/process/child_process.h"

namespace {

/// Wall time a `--plan-only` agent may take before the bench gives up on its plan.
constexpr std::chrono::milliseconds kPlanTimeout{std::chrono::minutes(5)};

/// A report value as the report writes it (null when absent).
nlohmann::json orNull(const std::optional<double>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

/// Rest-to-rest time-optimal duration T* of a path of length `length_m` under the speed limit
/// `v_max` and the acceleration limit `a_max`, corners ignored (the baseline of issue 12): a
/// trapezoidal profile L/v + v/a when the path is long enough to reach v_max (L ≥ v²/a),
/// otherwise the triangular 2·√(L/a).
double restToRestTimeBound(double length_m, double v_max, double a_max) {
  return length_m >= v_max * v_max / a_max ? length_m / v_max + v_max / a_max
                                           : 2.0 * std::sqrt(length_m / a_max);
}

/// Length of the polyline through `waypoints` (a JSON array of [x, y, z]).
double polylineLength(const nlohmann::json& waypoints) {
  double length = 0.0;
  for (std::size_t i = 1; i < waypoints.size(); ++i) {
    double sq = 0.0;
    for (std::size_t k = 0; k < 3; ++k) {
      const double d = waypoints[i][k].get<double>() - waypoints[i - 1][k].get<double>();
      sq += d * d;
    }
    length += std::sqrt(sq);
  }
  return length;
}

/// One vehicle's plan as `swarm_agent --plan-only` prints it, beside its bound.
struct PlannedVehicle {
  std::uint32_t id = 0;
  std::string status;  ///< the planner's status, or why no plan was read
  double path_length_m = 0.0;
  double tstar_s = 0.0;
  double planned_duration_s = 0.0;
};

/// Runs `swarm_agent --config <scenario> --id <id> --plan-only` and reads its JSON line.
PlannedVehicle planVehicle(const std::string& bin, const std::string& scenario_path,
                           const swarm::config::Scenario& scenario, std::uint32_t id,
                           const std::string& dir) {
  PlannedVehicle v;
  v.id = id;
  swarm::process::ChildProcess p(
      {bin + "/swarm_agent", "--config", scenario_path, "--id", std::to_string(id), "--plan-only"},
      swarm::process::ChildOptions{"", dir + "/plan_" + std::to_string(id) + ".err"});
  const std::optional<int> status = p.waitExit(kPlanTimeout);
  if (!status) {
    p.terminate(2.0);
    v.status = "timed out";
    return v;
  }
  const std::vector<std::string>& lines = p.lines();
  const auto j =
      lines.empty() ? nlohmann::json() : nlohmann::json::parse(lines.back(), nullptr, false);
  if (j.is_discarded() || !j.is_object()) {
    v.status = "no plan JSON (exit " + std::to_string(*status) + ")";
    return v;
  }
  v.status = j.value("status", "");
  v.path_length_m = polylineLength(j.at("waypoints"));
  v.tstar_s =
      restToRestTimeBound(v.path_length_m, scenario.limits.v_max_mps, scenario.limits.a_max_mps2);
  v.planned_duration_s = j.value("duration_s", 0.0);
  return v;
}

/// User plus system CPU seconds of the reaped children (and the descendants they reaped).
struct ChildCpu {
  double user_s = 0.0;
  double sys_s = 0.0;
};

ChildCpu childCpu() {
  rusage u{};
  getrusage(RUSAGE_CHILDREN, &u);
  auto seconds = [](const timeval& t) { return t.tv_sec + t.tv_usec * 1e-6; };
  return {seconds(u.ru_utime), seconds(u.ru_stime)};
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

/// Planned duration / T* over the vehicles that planned, and the largest T* among them.
nlohmann::json planSummary(const std::vector<PlannedVehicle>& planned) {
  double sum = 0.0, max_ratio = 0.0, tstar_max = 0.0;
  int n = 0;
  for (const PlannedVehicle& v : planned) {
    if (v.status != swarm::toString(swarm::PlanStatus::kOk) || v.tstar_s <= 0.0) continue;
    const double ratio = v.planned_duration_s / v.tstar_s;
    sum += ratio;
    max_ratio = std::max(max_ratio, ratio);
    tstar_max = std::max(tstar_max, v.tstar_s);
    ++n;
  }
  if (n == 0) return {{"planned", 0}};
  return {{"planned", n},
          {"planned_over_tstar_mean", sum / n},
          {"planned_over_tstar_max", max_ratio},
          {"tstar_max_s", tstar_max}};
}

/// The per-vehicle rows: plan, bound, and what the report says the vehicle finally flew.
nlohmann::json vehicleRows(const std::vector<PlannedVehicle>& planned,
                           const swarm::monitor::RunReport& r) {
  nlohmann::json rows = nlohmann::json::array();
  for (const PlannedVehicle& v : planned) {
    nlohmann::json row = {
        {"id", v.id},
        {"plan_status", v.status},
        {"path_length_m", v.path_length_m},
        {"tstar_s", v.tstar_s},
        {"planned_duration_s", v.planned_duration_s},
        {"planned_over_tstar", v.tstar_s > 0.0 ? nlohmann::json(v.planned_duration_s / v.tstar_s)
                                               : nlohmann::json(nullptr)},
        {"final_duration_s", nullptr},
        {"arrival_time_s", nullptr}};
    const auto it = r.per_vehicle.find(swarm::VehicleId(v.id));
    if (it != r.per_vehicle.end()) {
      if (it->second.timing) row["final_duration_s"] = it->second.timing->duration_s;
      row["arrival_time_s"] = orNull(it->second.arrival_time_s);
    }
    rows.push_back(row);
  }
  return rows;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"swarm_bench_scale: agreement time, makespan against T*, and CPU of local swarms"};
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
    const std::string path = scenario_dir + "/" + name + ".yaml";
    std::filesystem::create_directories(dir);
    swarm::config::Scenario scenario;
    try {
      scenario = swarm::config::loadScenario(path);
    } catch (const swarm::config::ScenarioError& e) {
      runs.push_back({{"scenario", name}, {"error", e.what()}});
      continue;
    }
    // The baseline first, each plan-only agent reaped before the CPU of the flight is counted.
    std::vector<PlannedVehicle> planned;
    for (const swarm::config::VehicleSpec& v : scenario.vehicles) {
      planned.push_back(planVehicle(bin, path, scenario, v.id.value(), dir));
    }
    const ChildCpu cpu0 = childCpu();
    const auto t0 = std::chrono::steady_clock::now();
    std::optional<int> status;
    {
      swarm::process::ChildProcess p(
          {bin + "/swarm_launch", path, "--out", dir, "--domain", std::to_string(domain++),
           "--plain"},
          swarm::process::ChildOptions{dir + "/launch.out", dir + "/launch.err"});
      while (!(status = p.poll())) std::this_thread::sleep_for(std::chrono::milliseconds(200));
    }
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const ChildCpu cpu1 = childCpu();
    const double user_s = cpu1.user_s - cpu0.user_s, sys_s = cpu1.sys_s - cpu0.sys_s;
    const auto count = static_cast<double>(scenario.vehicles.size());
    const nlohmann::json cpu = {
        {"user_s", user_s},
        {"sys_s", sys_s},
        {"total_s", user_s + sys_s},
        {"all_processes_per_vehicle_s", (user_s + sys_s) / count},
        {"note",
         "user+sys of swarm_launch and every process it waited for (agents, monitor, helpers); "
         "per vehicle = all processes of the run / vehicles, so it includes the monitor"}};
    const nlohmann::json plan = planSummary(planned);
    swarm::monitor::RunReport r;
    try {
      r = swarm::monitor::loadRunReport(dir + "/report.json");
    } catch (const swarm::monitor::RunReportError& e) {
      runs.push_back({{"scenario", name},
                      {"exit", *status},
                      {"error", e.what()},
                      {"plan", plan},
                      {"cpu", cpu},
                      {"per_vehicle", vehicleRows(planned, r)}});
      continue;
    }
    const double bytes = r.trajectory_bytes_mean;
    const double tstar_max = plan.value("tstar_max_s", 0.0);
    runs.push_back({{"scenario", name},
                    {"exit", *status},
                    {"vehicles", r.vehicles},
                    {"arrived", r.arrived},
                    {"arrivals", std::to_string(r.arrived) + "/" + std::to_string(r.vehicles)},
                    {"collisions", r.collisions},
                    {"separation_violations", r.separation_violations},
                    {"min_separation_m", orNull(r.min_separation_m)},
                    {"agreement_time_s", orNull(r.agreement_time_s)},
                    {"makespan_s", orNull(r.makespan_s)},
                    {"makespan_wall_s", orNull(r.makespan_wall_s)},
                    {"v_max_mps", scenario.limits.v_max_mps},
                    {"a_max_mps2", scenario.limits.a_max_mps2},
                    {"plan", plan},
                    {"makespan_over_tstar_max", r.makespan_s && tstar_max > 0.0
                                                    ? nlohmann::json(*r.makespan_s / tstar_max)
                                                    : nlohmann::json(nullptr)},
                    {"cpu", cpu},
                    {"run_wall_s", wall},
                    {"trajectory_messages", r.trajectory_messages},
                    {"trajectory_bytes_mean", bytes},
                    {"dense_equivalent_bytes_mean", r.dense_equivalent_bytes_mean},
                    {"dense_over_ours", bytes > 0 ? r.dense_equivalent_bytes_mean / bytes : 0.0},
                    {"state_latency", stateLatency(dir + "/recording.jsonl")},
                    {"per_vehicle", vehicleRows(planned, r)}});
    std::cerr << "swarm_bench_scale: " << name << " done (" << wall << " s)" << std::endl;
  }
  std::cout << nlohmann::json{{"runs", runs}}.dump(2) << std::endl;
  return 0;
}
