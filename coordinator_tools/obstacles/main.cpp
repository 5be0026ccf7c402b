/// swarm_obstacles: replays a scenario's scripted obstacles on the DDS domain. It learns the
/// swarm's launch from the committed trajectories (env::LaunchEpoch) and publishes each obstacle
/// as env::observe describes it: a static one once when it appears, a dynamic one at
/// kDynamicRateHz with its current position, and each one withdrawn once when it vanishes.

#include <CLI/CLI.hpp>
#include <iostream>
#include <map>
#include <thread>

#include "swarm/cli/runtime.h"
#include "swarm/dds/fast_dds_transport.h"
#include "swarm/env/obstacle_script.h"
#include "swarm/msg/validate.h"
#include "swarm/runtime/network.h"

namespace {

using swarm::cli::ExitCode;

constexpr std::chrono::milliseconds kLoopPeriod{10};
/// Wall rate of a dynamic obstacle's position updates (the brief's fixed 10 Hz observer).
constexpr double kDynamicRateHz = 10.0;
/// Wall seconds to stay on the domain after the last withdrawal, so reliable readers ack it.
constexpr double kDrainS = 1.0;
/// Wall seconds between two log lines about dropped trajectories (a flood must not flood logs).
constexpr double kDropLogPeriodS = 1.0;

/// Publication bookkeeping of one scripted obstacle.
struct Playback {
  bool published = false;  ///< at least one non-withdrawn message went out
  double next_s = 0.0;     ///< wall time of the next dynamic update
  bool withdrawn = false;  ///< the withdrawal went out; nothing more to do
};

std::string describe(const swarm::msg::Obstacle& m) {
  const auto& p = m.position_m;
  return "obstacle " + std::to_string(m.id) + (m.withdrawn ? " withdrawn" : " at") + " (" +
         std::to_string(p.x()) + ", " + std::to_string(p.y()) + ", " + std::to_string(p.z()) + ")";
}

/// Publishes what is due at now_s for one obstacle; returns true while it still has to be
/// played (not yet withdrawn).
bool play(const swarm::config::ScriptedObstacle& o, Playback& pb, double epoch_s, double now_s,
          double time_scale, swarm::agent::Transport& transport) {
  if (pb.withdrawn) return false;
  const auto m = swarm::env::observe(o, epoch_s, now_s, time_scale);
  if (!m) return true;
  if (m->withdrawn) {
    transport.publishObstacle(*m);
    swarm::cli::logLine("info", describe(*m));
    pb.withdrawn = true;
    return false;
  }
  const bool due = o.dynamic ? now_s >= pb.next_s : !pb.published;
  if (!due) return true;
  transport.publishObstacle(*m);
  if (!pb.published) swarm::cli::logLine("info", describe(*m) + " appeared");
  pb.published = true;
  pb.next_s = now_s + 1.0 / kDynamicRateHz;
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "swarm_obstacles: publishes a scenario's scripted obstacles (appear, move, vanish) "
      "relative to the swarm's launch, learnt from the committed trajectories.\nExit codes: "
      "0 every obstacle vanished, stopped by SIGINT/SIGTERM, or nothing to publish (sensed "
      "mode); 3 bad input; 4 internal error."};
  std::string config_path, log_level;
  swarm::agent::NetworkFlags net;
  app.add_option("--config", config_path, "scenario YAML file")->required();
  net.addTo(app);
  swarm::cli::addCommonFlags(app, log_level);
  CLI11_PARSE(app, argc, argv);
  return swarm::cli::runGuarded("swarm_obstacles", [&]() -> int {
    swarm::cli::initLogging("obstacles", log_level);
    const swarm::config::Scenario scenario = swarm::config::loadScenario(config_path);
    if (scenario.sensing.mode == swarm::config::SensingMode::kSensed) {
      swarm::cli::logLine("info",
                          "sensing.mode is sensed: vehicles sense the obstacles "
                          "themselves; nothing to publish");
      return ExitCode::kExitOk;
    }
    if (scenario.scripted_obstacles.empty()) {
      swarm::cli::logLine("info", "the scenario scripts no obstacles; nothing to publish");
      return ExitCode::kExitOk;
    }
    swarm::dds::DdsOptions options = swarm::agent::ddsOptionsFor(scenario, net, "obstacles");
    options.subscribe_states = false;
    auto transport = swarm::dds::makeFastDdsTransport(options);
    swarm::cli::installStopHandlers();
    const double time_scale = scenario.runtime.time_scale;
    swarm::env::LaunchEpoch epoch;
    std::map<std::uint32_t, Playback> playback;
    std::uint64_t dropped = 0;
    double next_drop_log_s = 0.0;
    swarm::cli::logLine("info", std::to_string(scenario.scripted_obstacles.size()) +
                                    " scripted obstacles; waiting for the swarm's launch");
    while (!swarm::cli::stopRequested()) {
      const double now = swarm::cli::wallClockNow();
      for (const swarm::msg::Trajectory& t : transport->poll().trajectories) {
        const std::string why = swarm::msg::validateTrajectory(t, now);
        if (!why.empty() || !scenario.vehicle(t.vehicle)) {
          ++dropped;
          if (now >= next_drop_log_s) {
            swarm::cli::logLine("warn", "dropped trajectory from vehicle " +
                                            std::to_string(t.vehicle.value()) + ": " +
                                            (why.empty() ? "not a scenario vehicle" : why) + " (" +
                                            std::to_string(dropped) + " dropped so far)");
            next_drop_log_s = now + kDropLogPeriodS;
          }
          continue;
        }
        if (epoch.observe(t)) {
          swarm::cli::logLine("info",
                              "swarm launch at " + std::to_string(*epoch.wallTime_s()) + " s");
        }
      }
      if (epoch.wallTime_s()) {
        bool pending = false;
        for (const swarm::config::ScriptedObstacle& o : scenario.scripted_obstacles) {
          pending |= play(o, playback[o.id], *epoch.wallTime_s(), now, time_scale, *transport);
        }
        if (!pending) {
          swarm::cli::logLine("info", "every obstacle vanished");
          std::this_thread::sleep_for(std::chrono::duration<double>(kDrainS));
          break;
        }
      }
      std::this_thread::sleep_for(kLoopPeriod);
    }
    return swarm::cli::leaveWithin("swarm_obstacles", swarm::cli::kLeaveLimitS, ExitCode::kExitOk,
                                   [&] { transport.reset(); });
  });
}
