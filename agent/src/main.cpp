/// swarm_agent: one vehicle process of the decentralized UAV swarm.

#include <CLI/CLI.hpp>
#include <chrono>
#include <iostream>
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

/// Period of the vehicle loop, wall clock.
constexpr std::chrono::milliseconds kLoopPeriod{5};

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
        const swarm::agent::NetworkFlags& net) {
  const double boot = swarm::cli::wallClockNow();  // the timeout counts from here
  swarm::plan::World world(scenario);
  const std::string name = "vehicle_" + std::to_string(id.value());
  auto transport =
      swarm::dds::makeFastDdsTransport(swarm::agent::ddsOptionsFor(scenario, net, name));
  swarm::agent::Vehicle vehicle(scenario, id, world, *transport, boot, swarm::cli::logLine);
  while (!vehicle.finished() && !swarm::cli::stopRequested()) {
    vehicle.step(swarm::cli::wallClockNow());
    std::this_thread::sleep_for(kLoopPeriod);
  }
  const swarm::agent::VehicleSummary s = vehicle.summary();
  std::cout << "vehicle " << id.value() << " " << swarm::msg::toString(vehicle.phase())
            << ": stretch " << s.stretch_factor << ", planned " << s.planned_duration_s
            << " s, flown " << s.flown_duration_s << " s, revisions " << s.revisions
            << ", relaunches " << s.relaunches << ", peers mismatched " << s.mismatched_peers
            << ", rejected " << s.counters.rejected << ", undecodable " << s.counters.undecodable;
  if (!vehicle.failureReason().empty()) std::cout << ", reason: " << vehicle.failureReason();
  if (swarm::cli::stopRequested()) std::cout << ", stopped by signal";
  std::cout << std::endl;
  return vehicle.phase() == swarm::msg::Phase::kArrived ? ExitCode::kExitOk
                                                        : ExitCode::kExitFailure;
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
  app.add_option("--config", config_path, "scenario YAML file")->required();
  app.add_option("--id", id_value, "this vehicle's id (as in the scenario)")->required();
  app.add_flag("--plan-only", plan_only, "plan, print the plan as JSON and exit");
  net.addTo(app);
  swarm::cli::addCommonFlags(app, log_level);
  CLI11_PARSE(app, argc, argv);
  try {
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
    return fly(scenario, id, net);
  } catch (const swarm::config::ScenarioError& e) {
    std::cerr << "swarm_agent: " << e.what() << std::endl;
    return ExitCode::kExitBadInput;
  } catch (const std::invalid_argument& e) {
    std::cerr << "swarm_agent: " << e.what() << std::endl;
    return ExitCode::kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "swarm_agent: internal error: " << e.what() << std::endl;
    return ExitCode::kExitInternal;
  }
}
