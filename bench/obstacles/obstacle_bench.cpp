/// swarm_bench_obstacles (issue 4): how fast the swarm reacts to a new obstacle.
///
/// 1. End to end, real processes (swarm_launch): from the obstacle's appearance (the injector's
///    observation time) to every affected vehicle's republished trajectory, and to the last
///    trajectory change of the run after it (an upper bound of the re-agreement: any later
///    change of anyone counts).
/// 2. In process, the replanning step itself against its baseline in the same run: the splice
///    replan after thesis §3.4 (roadmap update + detour between the waypoints around the blocked
///    part + regeneration of the tail from the splice, where the thesis regenerates all of it)
///    against planning the vehicle again from scratch from the splice point (query to the goal,
///    shortening, fit). Prints one JSON object.

#include <CLI/CLI.hpp>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <thread>

#include "swarm/cli/runtime.h"
#include "swarm/config/scenario.h"
#include "swarm/monitor/run_report.h"
#include "swarm/plan/replan.h"
#include "swarm/process/child_process.h"

namespace {

/// Reaction figures from a recording: appearance → each changed trajectory.
nlohmann::json reaction(const std::string& recording) {
  std::ifstream in(recording);
  std::optional<double> appeared;
  std::map<int, nlohmann::json> last;  // latest trajectory per vehicle
  std::map<int, double> changed_at;    // first change after the appearance
  double last_change = 0.0;
  for (std::string line; std::getline(in, line);) {
    const auto j = nlohmann::json::parse(line, nullptr, false);
    if (j.is_discarded()) continue;
    const std::string type = j.value("type", "");
    if (type == "obstacle" && !appeared) appeared = j["observed_time_s"].get<double>();
    if (type != "trajectory") continue;
    const int v = j["vehicle"].get<int>();
    const bool changed = last.count(v) && (last[v]["control_points"] != j["control_points"] ||
                                           last[v]["knots"] != j["knots"]);
    if (appeared && changed && j["recv_time_s"].get<double>() > *appeared) {
      if (!changed_at.count(v)) changed_at[v] = j["recv_time_s"].get<double>() - *appeared;
      last_change = std::max(last_change, j["recv_time_s"].get<double>() - *appeared);
    }
    last[v] = j;
  }
  if (!appeared) return {{"error", "no obstacle in the recording"}};
  double first_all = 0.0;
  nlohmann::json per = nlohmann::json::object();
  for (const auto& [v, t] : changed_at) {
    per[std::to_string(v)] = t;
    first_all = std::max(first_all, t);
  }
  return {{"affected_vehicles", changed_at.size()},
          {"to_every_affected_republished_s", first_all},
          {"to_last_change_s", last_change},
          {"per_vehicle_first_change_s", per}};
}

double msSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

/// The replan step against a fresh plan, on vehicle 1 of new_obstacle5 at 40 % of its flight.
nlohmann::json replanStep(const std::string& scenario_path, int repeats) {
  const swarm::config::Scenario sc = swarm::config::loadScenario(scenario_path);
  swarm::plan::World world(sc);
  const swarm::plan::PlanOptions opts = swarm::plan::planOptionsFor(sc);
  const swarm::config::VehicleSpec& v = sc.vehicles.front();
  const swarm::plan::VehiclePlan p = swarm::plan::planVehicle(world, v.start_m, v.goal_m, opts);
  if (p.status != swarm::PlanStatus::kOk) return {{"error", "no plan"}};
  const swarm::env::Sphere& debris =
      std::get<swarm::env::Sphere>(sc.scripted_obstacles.front().shape);
  auto t0 = std::chrono::steady_clock::now();
  world.applyStaticObstacle(debris);
  const double apply_ms = msSince(t0);
  swarm::plan::ReplanInput in;
  in.current = &*p.spline;
  in.splice_time_s = 0.4 * p.spline->duration();
  in.route = p.waypoints;
  in.route_times = p.waypoint_times;
  in.goal_m = v.goal_m;
  const swarm::plan::ReplanOptions ro;
  const swarm::plan::WorldValidity validity(world, opts);
  double splice_ms = 0.0, fresh_ms = 0.0;
  int ok = 0;
  for (int i = 0; i < repeats; ++i) {
    t0 = std::chrono::steady_clock::now();
    const auto r = swarm::plan::avoidStatic(in, {}, validity, opts, ro);
    splice_ms += msSince(t0);
    ok += r.ok();
    t0 = std::chrono::steady_clock::now();
    const swarm::plan::VehiclePlan fresh =
        swarm::plan::planVehicle(world, p.spline->eval(in.splice_time_s), v.goal_m, opts);
    fresh_ms += msSince(t0);
    ok += fresh.status == swarm::PlanStatus::kOk;
  }
  return {{"repeats", repeats},
          {"both_succeeded", ok == 2 * repeats},
          {"apply_static_obstacle_ms", apply_ms},
          {"splice_replan_ms_mean", splice_ms / repeats},
          {"fresh_plan_ms_mean", fresh_ms / repeats},
          {"splice_over_fresh", splice_ms / fresh_ms}};
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"swarm_bench_obstacles: time from a new obstacle to the re-agreed trajectories"};
  std::vector<std::string> scenarios = {"new_obstacle5", "new_obstacle16"};
  std::string scenario_dir = "configs/scenarios", out_dir = "out/bench_obstacles";
  int domain = 70, repeats = 20;
  app.add_option("--scenarios", scenarios, "scenario names in --scenario-dir");
  app.add_option("--scenario-dir", scenario_dir, "directory of the scenario files");
  app.add_option("--out", out_dir, "output directory");
  app.add_option("--domain", domain, "first DDS domain id (one per run)");
  app.add_option("--repeats", repeats, "repetitions of the in-process replan step");
  CLI11_PARSE(app, argc, argv);
  return swarm::cli::runGuarded("swarm_bench_obstacles", [&]() -> int {
    const std::string bin = swarm::process::executableDir();
    nlohmann::json out;
    out["replan_step"] = replanStep(scenario_dir + "/new_obstacle5.yaml", repeats);
    nlohmann::json runs = nlohmann::json::array();
    for (const std::string& name : scenarios) {
      const std::string dir = out_dir + "/" + name;
      std::filesystem::create_directories(dir);
      swarm::process::ChildProcess p(
          {bin + "/swarm_launch", scenario_dir + "/" + name + ".yaml", "--out", dir, "--domain",
           std::to_string(domain++), "--plain"},
          swarm::process::ChildOptions{dir + "/launch.out", dir + "/launch.err"});
      std::optional<int> status;
      while (!(status = p.poll())) std::this_thread::sleep_for(std::chrono::milliseconds(200));
      nlohmann::json run = {{"scenario", name}, {"exit", *status}};
      try {
        const swarm::monitor::RunReport r = swarm::monitor::loadRunReport(dir + "/report.json");
        run["vehicles"] = r.vehicles;
        run["arrived"] = r.arrived;
        run["collisions"] = r.collisions;
        run["separation_violations"] = r.separation_violations;
        run["min_obstacle_clearance_m"] = r.min_obstacle_clearance_m
                                              ? nlohmann::json(*r.min_obstacle_clearance_m)
                                              : nlohmann::json(nullptr);
        run["safety_distance_m"] = r.safety_distance_m;
        run["roadmap_digests_equal"] = r.roadmap_digests_equal;
      } catch (const swarm::monitor::RunReportError& e) {
        run["error"] = e.what();
      }
      run["reaction"] = reaction(dir + "/recording.jsonl");
      runs.push_back(run);
      std::cerr << "swarm_bench_obstacles: " << name << " done" << std::endl;
    }
    out["runs"] = runs;
    std::cout << out.dump(2) << std::endl;
    return 0;
  });
}
