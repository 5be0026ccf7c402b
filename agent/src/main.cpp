/// swarm_agent: one vehicle process of the decentralized UAV swarm.

#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <iostream>
#include <optional>
#include <sstream>
#include <thread>

#include "plan_json.h"
#include "swarm/agent/vehicle.h"
#include "swarm/cli/runtime.h"
#include "swarm/config/scenario.h"
#include "swarm/dds/fast_dds_transport.h"
#include "swarm/plan/pipeline.h"
#include "swarm/runtime/network.h"

namespace {

using swarm::cli::ExitCode;

/// Period of the vehicle loop in flight, wall clock: the in-flight checks react within it.
constexpr std::chrono::milliseconds kFlightLoopPeriod{5};
/// Period of the vehicle loop on the ground (planning, negotiating, arrived): a negotiation
/// round waits for messages that take tens to hundreds of milliseconds, and every wake-up of
/// 65 processes on 2 cores is CPU that Fast DDS's discovery lacks (64 bare participants of
/// dds_probe matched each other in 23-30 s with a 1 ms loop, in 14-18 s with a 20 ms one).
constexpr std::chrono::milliseconds kGroundLoopPeriod{20};
/// Period of the body-state file updates, wall seconds.
constexpr double kBodyFilePeriodS = 0.1;
/// How often the heartbeat thread looks whether a state is overdue (the beacon keeps the rate).
constexpr std::chrono::milliseconds kHeartbeatPeriod{50};
/// How long a state may be overdue before the heartbeat thread publishes it instead of the
/// loop (which steps every 5-20 ms when it keeps up), wall seconds.
constexpr double kHeartbeatLateS = 0.1;

/// Ticks the vehicle's heartbeat from its own thread until destroyed (then joined), so states
/// keep flowing while a step plans or negotiates for seconds on a loaded machine.
class HeartbeatThread {
 public:
  HeartbeatThread(swarm::agent::Vehicle& vehicle, std::function<double()> now)
      : thread_([this, &vehicle, now = std::move(now)] { run(vehicle, now); }) {}
  ~HeartbeatThread() {
    stop_.store(true);
    thread_.join();
  }
  HeartbeatThread(const HeartbeatThread&) = delete;
  HeartbeatThread& operator=(const HeartbeatThread&) = delete;

 private:
  void run(swarm::agent::Vehicle& vehicle, const std::function<double()>& now) {
    bool failing = false;
    while (!stop_.load()) {
      try {
        vehicle.heartbeat(now(), kHeartbeatLateS);
        failing = false;
      } catch (const std::exception& e) {
        // The loop's own writes report the same middleware failure; log each spell once.
        if (!failing) swarm::cli::logLine("error", std::string("heartbeat: ") + e.what());
        failing = true;
      }
      std::this_thread::sleep_for(kHeartbeatPeriod);
    }
  }

  std::atomic<bool> stop_{false};
  std::thread thread_;
};

/// Options of a flying vehicle process beyond the network.
struct FlyOptions {
  std::string body_file;        ///< where the simulated body's position is kept across restarts
  double clock_offset_s = 0.0;  ///< fault injection: this vehicle's clock runs off by this much
};

/// The body position a previous incarnation of this vehicle left, if the file holds one for it.
/// A malformed file is bad input (named), never silently ignored.
std::optional<swarm::Vec3> readBody(const std::string& path, swarm::VehicleId id) {
  std::ifstream in(path);
  if (!in) return std::nullopt;
  std::string word;
  std::uint32_t who = 0;
  double x = 0, y = 0, z = 0;
  if (!(in >> word >> who >> x >> y >> z) || word != "vehicle" || !std::isfinite(x) ||
      !std::isfinite(y) || !std::isfinite(z)) {
    throw std::invalid_argument(path + ": body file: expected 'vehicle <id> <x> <y> <z>'");
  }
  if (who != id.value()) {
    throw std::invalid_argument(path + ": body file: belongs to vehicle " + std::to_string(who));
  }
  return swarm::Vec3(x, y, z);
}

/// Replaces the body file atomically (write, then rename), so a kill never leaves half a file.
void writeBody(const std::string& path, swarm::VehicleId id, const swarm::Vec3& p) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    out.precision(17);
    out << "vehicle " << id.value() << " " << p.x() << " " << p.y() << " " << p.z() << "\n";
  }
  std::rename(tmp.c_str(), path.c_str());
}

int planOnly(const swarm::config::Scenario& scenario, swarm::VehicleId id) {
  const swarm::config::VehicleSpec* spec = scenario.vehicle(id);
  const swarm::plan::World world(scenario);
  const auto t0 = std::chrono::steady_clock::now();
  const swarm::plan::VehiclePlan plan = swarm::plan::planVehicle(
      world, spec->start_m, spec->goal_m, swarm::plan::planOptionsFor(scenario));
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  std::cout << swarm::agent::planToJson(id, world, plan, ms).dump() << std::endl;
  return plan.status == swarm::PlanStatus::kOk ? ExitCode::kExitOk : ExitCode::kExitPlanFailed;
}

int fly(const swarm::config::Scenario& scenario, swarm::VehicleId id,
        const swarm::agent::NetworkFlags& net, const FlyOptions& fo) {
  auto now = [&] { return swarm::cli::wallClockNow() + fo.clock_offset_s; };
  const double boot = now();  // the timeout counts from here
  const std::optional<swarm::Vec3> body =
      fo.body_file.empty() ? std::nullopt : readBody(fo.body_file, id);
  swarm::plan::World world(scenario);
  const std::string name = "vehicle_" + std::to_string(id.value());
  auto transport =
      swarm::dds::makeFastDdsTransport(swarm::agent::ddsOptionsFor(scenario, net, name));
  swarm::agent::Vehicle vehicle(scenario, id, world, *transport, boot, swarm::cli::logLine, body,
                                now);
  double next_body_s = 0.0;
  {
    const HeartbeatThread heartbeat(vehicle, now);
    while (!vehicle.finished() && !swarm::cli::stopRequested()) {
      const double t = now();
      vehicle.step(t);
      if (!fo.body_file.empty() && t >= next_body_s) {
        writeBody(fo.body_file, id, vehicle.bodyPosition(t));
        next_body_s = t + kBodyFilePeriodS;
      }
      std::this_thread::sleep_for(
          vehicle.phase() == swarm::msg::Phase::kFlying ? kFlightLoopPeriod : kGroundLoopPeriod);
    }
  }
  if (!fo.body_file.empty() && vehicle.phase() == swarm::msg::Phase::kArrived) {
    std::remove(fo.body_file.c_str());  // landed: a later start begins from the scenario again
  }
  const swarm::agent::VehicleSummary s = vehicle.summary();
  std::cout << "vehicle " << id.value() << " " << swarm::msg::toString(vehicle.phase())
            << ": stretch " << s.stretch_factor << ", delay " << s.delay_s << " s, planned "
            << s.planned_duration_s << " s, flown " << s.flown_duration_s << " s, revisions "
            << s.revisions << ", relaunches " << s.relaunches << ", rejoins " << s.rejoins
            << ", peers mismatched " << s.mismatched_peers << ", rejected " << s.counters.rejected
            << ", undecodable " << s.counters.undecodable << ", unknown_vehicle "
            << s.membership.unknown_vehicle << ", duplicate_writer "
            << s.membership.duplicate_writer << ", partition_mismatch "
            << s.membership.partition_mismatch;
  if (!vehicle.failureReason().empty()) std::cout << ", reason: " << vehicle.failureReason();
  if (swarm::cli::stopRequested()) std::cout << ", stopped by signal";
  std::cout << std::endl;
  const int code =
      vehicle.phase() == swarm::msg::Phase::kArrived ? ExitCode::kExitOk : ExitCode::kExitFailure;
  // The vehicle never touches the transport once it stopped stepping.
  return swarm::cli::leaveWithin("swarm_agent", swarm::cli::kLeaveLimitS, code,
                                 [&] { transport.reset(); });
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "swarm_agent: one vehicle process of the decentralized UAV swarm.\n"
      "Exit codes: 0 arrived (or planned, with --plan-only), 1 failed, 2 no plan, "
      "3 bad input, 4 internal error."};
  std::string config_path;
  std::uint32_t id_value = 0;
  bool plan_only = false;
  std::string log_level;
  swarm::agent::NetworkFlags net;
  FlyOptions fo;
  app.add_option("--config", config_path, "scenario YAML file")->required();
  app.add_option("--id", id_value, "this vehicle's id (as in the scenario)")->required();
  app.add_flag("--plan-only", plan_only, "plan, print the plan as JSON and exit");
  app.add_option("--body-file", fo.body_file,
                 "keep the simulated body's position in this file; a restart resumes from it");
  app.add_option("--clock-offset-s", fo.clock_offset_s,
                 "fault injection: run this vehicle's clock off by this many seconds")
      ->check(CLI::Range(-3600.0, 3600.0));
  net.addTo(app);
  swarm::cli::addCommonFlags(app, log_level);
  CLI11_PARSE(app, argc, argv);
  return swarm::cli::runGuarded("swarm_agent", [&]() -> int {
    swarm::cli::initLogging("vehicle_" + std::to_string(id_value), log_level);
    const swarm::config::Scenario scenario = swarm::config::loadScenario(config_path);
    const swarm::VehicleId id(id_value);
    if (!scenario.vehicle(id)) {
      std::cerr << "swarm_agent: " << config_path << ": vehicles: no vehicle with id " << id_value
                << std::endl;
      return ExitCode::kExitBadInput;
    }
    if (plan_only) return planOnly(scenario, id);
    swarm::cli::installStopHandlers();
    return fly(scenario, id, net, fo);
  });
}
