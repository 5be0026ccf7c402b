/// swarm_monitor: an independent DDS observer that records the run and writes its report.

#include <CLI/CLI.hpp>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <thread>

#include "swarm/agent/rejoin_policy.h"
#include "swarm/cli/runtime.h"
#include "swarm/dds/fast_dds_transport.h"
#include "swarm/dds/ros2_mirror.h"
#include "swarm/dds/wire_size.h"
#include "swarm/monitor/flight_recorder.h"
#include "swarm/runtime/network.h"

namespace {

using swarm::cli::ExitCode;

constexpr std::chrono::milliseconds kLoopPeriod{10};
/// Wall seconds between progress lines.
constexpr double kProgressPeriodS = 0.5;
/// Wall seconds to keep listening after everyone is done, for the last states in flight.
constexpr double kDrainS = 0.3;

nlohmann::json progressJson(const swarm::monitor::Progress& p) {
  nlohmann::json j;
  j["min_separation_m"] = std::isfinite(p.min_separation_m) ? nlohmann::json(p.min_separation_m)
                                                            : nlohmann::json(nullptr);
  nlohmann::json v = nlohmann::json::object();
  for (const auto& [id, s] : p.vehicles) {
    v[std::to_string(id.value())] = {{"phase", swarm::msg::toString(s.phase)},
                                     {"progress", s.progress},
                                     {"eta_s", s.eta_s},
                                     {"revision", s.revision}};
  }
  j["vehicles"] = v;
  return j;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "swarm_monitor: records every trajectory revision and state of a swarm run and "
      "writes report.json and recording.jsonl.\nExit codes: 0 all arrived without "
      "collision or separation violation, 1 otherwise or timed out, 3 bad input, "
      "4 internal error."};
  std::string config_path, out_dir = "out", log_level;
  double timeout_s = 0.0;
  bool progress = false;
  bool ros2_mirror = false;
  swarm::agent::NetworkFlags net;
  swarm::monitor::MonitorOptions referee;
  app.add_option("--config", config_path, "scenario YAML file")->required();
  app.add_option("--out", out_dir, "directory for report.json and recording.jsonl");
  app.add_option("--timeout", timeout_s,
                 "give up after this many wall seconds (default: scenario)");
  app.add_flag("--progress", progress, "print a 'progress {json}' line twice a second");
  app.add_flag("--ros2-mirror", ros2_mirror,
               "also publish paths and poses on ROS 2 topics rt/swarm/vehicle_<id>/{path,pose} "
               "and the world frame on rt/tf_static");
  app.add_option("--clock-offset-tolerance", referee.clock_offset_tolerance_s,
                 "flag vehicles whose clock is off by more than this many seconds (default " +
                     std::to_string(referee.clock_offset_tolerance_s) + ")");
  net.addTo(app);
  swarm::cli::addCommonFlags(app, log_level);
  CLI11_PARSE(app, argc, argv);
  return swarm::cli::runGuarded("swarm_monitor", [&]() -> int {
    swarm::cli::initLogging("monitor", log_level);
    const swarm::config::Scenario scenario = swarm::config::loadScenario(config_path);
    if (timeout_s <= 0.0) timeout_s = scenario.runtime.timeout_wall_s + 30.0;
    std::filesystem::create_directories(out_dir);
    swarm::plan::World world(scenario);
    auto transport =
        swarm::dds::makeFastDdsTransport(swarm::agent::ddsOptionsFor(scenario, net, "monitor"));
    std::unique_ptr<swarm::dds::Ros2Mirror> mirror;
    if (ros2_mirror) {
      mirror = std::make_unique<swarm::dds::Ros2Mirror>(
          swarm::agent::ddsOptionsFor(scenario, net, "monitor_ros2"));
    }
    std::ofstream recording(out_dir + "/recording.jsonl");
    if (!recording) throw std::runtime_error("cannot write " + out_dir + "/recording.jsonl");
    const double start = swarm::cli::wallClockNow();
    swarm::monitor::FlightRecorder recorder(
        scenario, world, recording,
        [](const swarm::msg::Trajectory& t) { return swarm::dds::serializedSize(t); }, start,
        referee, swarm::cli::logLine);
    std::cout << "ready" << std::endl;
    swarm::cli::installStopHandlers();
    double next_progress = start, done_at = 0.0;
    swarm::agent::RejoinPolicy rejoin;
    bool timed_out = false;
    while (!swarm::cli::stopRequested()) {
      const double now = swarm::cli::wallClockNow();
      const swarm::agent::Inbox inbox = transport->poll();
      if (mirror) mirror->publish(inbox);
      recorder.ingest(inbox, now);
      // A vehicle the others hear but the monitor does not: a discovery or handshake that never
      // completed. Join again as a new participant.
      if (const auto unheard = recorder.heardOnlyByVehicles(now)) {
        if (rejoin.due(now, true)) {
          if (transport->rejoin()) {
            swarm::cli::logLine("warn", "vehicle " + std::to_string(unheard->value()) +
                                            " is heard by the vehicles but not by the monitor: "
                                            "rejoined the DDS domain");
          }
        }
      } else {
        rejoin.reset();
      }
      if (progress && now >= next_progress) {
        std::cout << "progress " << progressJson(recorder.progress(now)).dump() << std::endl;
        next_progress = now + kProgressPeriodS;
      }
      if (recorder.allDone()) {
        if (done_at == 0.0) done_at = now;
        if (now - done_at >= kDrainS) break;
      }
      if (now - start > timeout_s) {
        timed_out = true;
        break;
      }
      std::this_thread::sleep_for(kLoopPeriod);
    }
    swarm::monitor::RunReport report = recorder.finish(swarm::cli::wallClockNow());
    report.timed_out = timed_out;
    std::ofstream(out_dir + "/report.json") << nlohmann::json(report).dump(2) << '\n';
    std::cout << "report " << out_dir << "/report.json" << std::endl;
    const bool ok = !timed_out && report.succeeded();
    if (timed_out)
      swarm::cli::logLine("error", "timed out after " + std::to_string(timeout_s) + " s");
    return swarm::cli::leaveWithin("swarm_monitor", swarm::cli::kLeaveLimitS,
                                   ok ? ExitCode::kExitOk : ExitCode::kExitFailure, [&] {
                                     mirror.reset();
                                     transport.reset();
                                   });
  });
}
