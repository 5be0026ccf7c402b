/// swarm_launch: runs a whole scenario on this machine — one swarm_agent process per vehicle
/// plus the monitor — shows live progress and prints the report.

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <thread>

#include "progress_view.h"
#include "swarm/cli/runtime.h"
#include "swarm/config/scenario.h"
#include "swarm/monitor/run_report.h"
#include "swarm/process/child_process.h"

namespace {

using swarm::cli::ExitCode;
using swarm::process::ChildProcess;

/// Wall seconds to wait for the monitor's DDS reader before starting vehicles.
constexpr double kMonitorReadyTimeoutS = 30.0;

struct Options {
  std::string scenario_path;
  std::string out_dir;
  double timeout_s = 0.0;
  int domain_id = -1;
  std::string transport;
  /// DDS Security root made by scripts/make_certs (one directory per participant); empty: off.
  std::string security_root;
  /// Fault injection: every vehicle holds each received RTPS message this long; 0: off. The
  /// monitor and the obstacle injector are not delayed, so the record of the flight is not.
  double inject_delay_ms = 0.0;
  std::string log_level = "info";
  bool plain = false;
};

/// The network flags of the child that joins as `participant` ("monitor", "vehicle_<id>"): the
/// same domain and transport for all, each its own directory under the security root, and the
/// injected delay for vehicles only.
std::vector<std::string> networkArgs(const Options& o, const std::string& participant) {
  std::vector<std::string> a;
  if (o.domain_id >= 0) a.insert(a.end(), {"--domain", std::to_string(o.domain_id)});
  if (!o.transport.empty()) a.insert(a.end(), {"--transport", o.transport});
  if (!o.security_root.empty()) {
    a.insert(a.end(), {"--security-dir", o.security_root + "/" + participant});
  }
  if (o.inject_delay_ms > 0.0 && participant.rfind("vehicle_", 0) == 0) {
    a.insert(a.end(), {"--inject-delay-ms", std::to_string(o.inject_delay_ms)});
  }
  return a;
}

/// Accepts a make_certs output root: a directory holding at least the monitor's directory
/// (each vehicle's directory is checked by that vehicle, which names the missing file).
std::string checkSecurityRoot(const std::string& root) {
  if (!std::filesystem::is_directory(root)) return "'" + root + "' is not a directory";
  if (!std::filesystem::is_directory(root + "/monitor")) {
    return "'" + root + "' has no monitor/ directory (create it with scripts/make_certs " + root +
           " --monitor)";
  }
  return "";
}

/// A report value as JSON prints it (null when absent).
nlohmann::json shown(const std::optional<double>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

void printSummary(const swarm::monitor::RunReport& r) {
  std::cout << "\nscenario " << r.scenario << ": " << r.arrived << "/" << r.vehicles
            << " arrived, collisions " << r.collisions << ", separation violations "
            << r.separation_violations << "\n"
            << "  min separation " << shown(r.min_separation_m) << " m (required "
            << nlohmann::json(r.required_separation_m) << "), min obstacle clearance "
            << shown(r.min_obstacle_clearance_m) << " m\n"
            << "  roadmap digests equal: " << nlohmann::json(r.roadmap_digests_equal)
            << ", agreement " << shown(r.agreement_time_s) << " s, makespan " << shown(r.makespan_s)
            << " s simulated\n"
            << "  trajectory messages " << r.trajectory_messages << ", mean "
            << nlohmann::json(r.trajectory_bytes_mean) << " bytes (dense 50 Hz equivalent "
            << nlohmann::json(r.dense_equivalent_bytes_mean) << " bytes)\n";
  for (const auto& [id, v] : r.per_vehicle) {
    std::cout << "  vehicle " << id.value() << ": " << v.phase;
    if (v.timing) {
      std::cout << ", stretch " << v.timing->stretch_factor << ", delay " << v.timing->delay_s
                << " s, flight " << v.timing->duration_s << " s, ";
    } else {
      std::cout << ", no final trajectory, ";
    }
    std::cout << v.trajectory_messages << " trajectory messages\n";
  }
}

int run(const Options& o) {
  const swarm::config::Scenario scenario = swarm::config::loadScenario(o.scenario_path);
  const std::string out = o.out_dir.empty() ? "out/" + scenario.name : o.out_dir;
  std::filesystem::create_directories(out);
  const std::string bin = swarm::process::executableDir();
  const double timeout = o.timeout_s > 0.0 ? o.timeout_s : scenario.runtime.timeout_wall_s + 30.0;
  const auto net = networkArgs(o, "monitor");

  std::vector<std::string> margv = {
      bin + "/swarm_monitor", "--config",    o.scenario_path, "--out",     out,
      "--progress",           "--log-level", o.log_level,     "--timeout", std::to_string(timeout)};
  margv.insert(margv.end(), net.begin(), net.end());
  ChildProcess monitor(margv, swarm::process::ChildOptions{"", out + "/monitor.log"});
  const auto t0 = std::chrono::steady_clock::now();
  auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  bool ready = false;
  std::vector<std::string> pending;
  while (!ready && elapsed() < kMonitorReadyTimeoutS && !monitor.poll()) {
    for (const std::string& l : monitor.readLines()) {
      if (l == "ready") ready = true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (!ready) {
    std::cerr << "swarm_launch: the monitor did not start; see " << out << "/monitor.log\n";
    return ExitCode::kExitInternal;
  }
  // The obstacle injector, when the scenario broadcasts scripted obstacles; it learns the launch
  // from the trajectories, so it only has to be up before the vehicles commit.
  std::unique_ptr<ChildProcess> obstacles;
  if (!scenario.scripted_obstacles.empty() &&
      scenario.sensing.mode == swarm::config::SensingMode::kBroadcast) {
    std::vector<std::string> oargv = {bin + "/swarm_obstacles", "--config", o.scenario_path,
                                      "--log-level", o.log_level};
    const auto onet = networkArgs(o, "obstacles");
    oargv.insert(oargv.end(), onet.begin(), onet.end());
    obstacles = std::make_unique<ChildProcess>(
        oargv, swarm::process::ChildOptions{out + "/obstacles.out", out + "/obstacles.log"});
  }
  std::vector<std::unique_ptr<ChildProcess>> agents;
  for (const swarm::config::VehicleSpec& v : scenario.vehicles) {
    const std::string id = std::to_string(v.id.value());
    std::vector<std::string> argv = {bin + "/swarm_agent", "--config", o.scenario_path, "--id", id,
                                     "--log-level",        o.log_level};
    const auto vnet = networkArgs(o, "vehicle_" + id);
    argv.insert(argv.end(), vnet.begin(), vnet.end());
    agents.push_back(std::make_unique<ChildProcess>(
        argv, swarm::process::ChildOptions{out + "/vehicle_" + id + ".out",
                                           out + "/vehicle_" + id + ".log"}));
  }
  std::cout << "swarm_launch: " << scenario.name << ": " << agents.size() << " vehicle processes"
            << (obstacles ? ", the obstacle injector" : "") << " and the monitor started; logs in "
            << out << std::endl;
  swarm::launch::ProgressView view(!o.plain && ::isatty(STDOUT_FILENO), 2.0);
  swarm::cli::installStopHandlers();
  std::optional<int> monitor_status;
  bool timed_out = false;
  while (!(monitor_status = monitor.poll())) {
    for (const std::string& l : monitor.readLines()) {
      if (l.rfind("progress ", 0) == 0) {
        const auto p = nlohmann::json::parse(l.substr(9), nullptr, false);
        if (!p.is_discarded()) view.update(p, elapsed());
      }
    }
    if (elapsed() > timeout + 10.0 || swarm::cli::stopRequested()) {
      timed_out = elapsed() > timeout + 10.0;
      monitor_status = monitor.terminate(3.0);
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  int failed_agents = 0;
  for (std::size_t i = 0; i < agents.size(); ++i) {
    std::optional<int> s = agents[i]->poll();
    const auto deadline = elapsed() + 5.0;
    while (!s && elapsed() < deadline) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      s = agents[i]->poll();
    }
    const int status = s ? *s : agents[i]->terminate(2.0);
    if (status != 0) {
      ++failed_agents;
      std::cerr << "swarm_launch: vehicle " << scenario.vehicles[i].id.value() << " exited with "
                << status << "; see " << out << "/vehicle_" << scenario.vehicles[i].id.value()
                << ".log\n";
    }
  }
  if (obstacles) {
    const std::optional<int> s = obstacles->poll();
    const int status = s ? *s : obstacles->terminate(2.0);
    if (status != 0) {
      ++failed_agents;
      std::cerr << "swarm_launch: swarm_obstacles exited with " << status << "; see " << out
                << "/obstacles.log\n";
    }
  }
  std::optional<swarm::monitor::RunReport> report;
  try {
    report = swarm::monitor::loadRunReport(out + "/report.json");
  } catch (const swarm::monitor::RunReportError& e) {
    std::cerr << "swarm_launch: no report: " << e.what() << "; see " << out << "/monitor.log\n";
    return ExitCode::kExitFailure;
  }
  printSummary(*report);
  std::cout << "report: " << out << "/report.json, recording: " << out << "/recording.jsonl"
            << std::endl;
  ChildProcess render(
      {bin + "/swarm_report", out + "/recording.jsonl", "--out", out, "--log-level", "warn"},
      swarm::process::ChildOptions{out + "/report_render.out", out + "/report_render.log"});
  while (!render.poll()) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  if (*render.poll() == 0) {
    std::cout << "visual report: " << out << "/report.html" << std::endl;
  } else {
    std::cerr << "swarm_launch: the visual report was not rendered; see " << out
              << "/report_render.log\n";
  }
  if (timed_out) std::cerr << "swarm_launch: timed out after " << timeout << " s\n";
  const bool ok = !timed_out && failed_agents == 0 && monitor_status == 0;
  return ok ? ExitCode::kExitOk : ExitCode::kExitFailure;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "swarm_launch: runs a scenario as one process per vehicle plus the monitor.\n"
      "Exit codes: 0 all arrived with no collision or separation violation, 1 a vehicle "
      "failed, a collision happened or it timed out, 3 bad input, 4 internal error."};
  Options o;
  app.add_option("scenario", o.scenario_path, "scenario YAML file")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--out", o.out_dir, "output directory (default out/<scenario name>)");
  app.add_option("--timeout", o.timeout_s, "wall seconds before giving up (default: scenario)");
  app.add_option("--domain", o.domain_id, "DDS domain id for every process")
      ->check(CLI::Range(0, 232));
  app.add_option("--transport", o.transport, "udp (the default) or builtin (shared memory + UDP)")
      ->check(swarm::cli::namesOf<swarm::config::TransportKind>());
  app.add_option("--security-dir", o.security_root,
                 "DDS Security: scripts/make_certs output; each process gets its own directory")
      ->check(CLI::Validator(checkSecurityRoot, "DIR"));
  app.add_option("--inject-delay-ms", o.inject_delay_ms,
                 "fault injection: every vehicle delays each received RTPS message by MS ms")
      ->check(CLI::Range(0.0, 10000.0));
  app.add_flag("--plain", o.plain, "plain progress lines even on a terminal");
  swarm::cli::addCommonFlags(app, o.log_level);
  CLI11_PARSE(app, argc, argv);
  return swarm::cli::runGuarded("swarm_launch", [&] {
    swarm::cli::initLogging("launch", o.log_level);
    return run(o);
  });
}
