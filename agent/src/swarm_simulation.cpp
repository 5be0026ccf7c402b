#include "swarm/agent/swarm_simulation.h"

#include <cmath>
#include <ctime>
#include <limits>
#include <memory>
#include <random>
#include <stdexcept>

#include "swarm/agent/in_memory_bus.h"
#include "swarm/core/format.h"
#include "swarm/plan/pipeline.h"

namespace swarm::agent {

namespace {

/// Boot time of every vehicle on the simulated wall clock (any positive epoch works).
constexpr double kBootWallS = 1000.0;

double threadCpu_s() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

}  // namespace

void SimulationOptions::validate() const {
  if (!(tick_wall_s > 0.0) || !std::isfinite(tick_wall_s)) {
    throw std::invalid_argument("simulation: tick_wall_s must be positive (" +
                                core::fmt(tick_wall_s) + ")");
  }
  if (max_loop_ticks < 1) {
    throw std::invalid_argument("simulation: max_loop_ticks must be at least 1 (" +
                                std::to_string(max_loop_ticks) + ")");
  }
  if (!(latency_wall_s >= 0.0) || !std::isfinite(latency_wall_s)) {
    throw std::invalid_argument("simulation: latency_wall_s must be finite and not negative (" +
                                core::fmt(latency_wall_s) + ")");
  }
}

SimulationResult simulateSwarm(const config::Scenario& scenario, const SimulationOptions& options,
                               const LogFn& log) {
  options.validate();
  double now = kBootWallS;
  InMemoryBus bus;
  bus.setClock([&now] { return now; });
  bus.setLatency(options.latency_wall_s);
  std::vector<std::unique_ptr<plan::World>> worlds;
  const bool shared_world = scenario.scripted_obstacles.empty();
  if (shared_world) worlds.push_back(std::make_unique<plan::World>(scenario));
  std::vector<std::unique_ptr<Vehicle>> vehicles;
  for (const config::VehicleSpec& spec : scenario.vehicles) {
    if (!shared_world) worlds.push_back(std::make_unique<plan::World>(scenario));
    const std::string who = "vehicle_" + std::to_string(spec.id.value()) + " ";
    LogFn line = [](const std::string&, const std::string&) {};
    if (log) {
      line = [&log, &now, who](const std::string& level, const std::string& text) {
        log(level, core::fmt(now - kBootWallS) + " " + who + text);
      };
    }
    vehicles.push_back(std::make_unique<Vehicle>(scenario, spec.id, *worlds.back(),
                                                 bus.connect(spec.id), now, line));
  }
  SimulationResult r;
  r.vehicles = vehicles.size();
  std::mt19937 draw(options.seed);
  std::uniform_int_distribution<int> period(1, options.max_loop_ticks);
  std::vector<int> loop_ticks;
  for (std::size_t i = 0; i < vehicles.size(); ++i) loop_ticks.push_back(period(draw));
  std::vector<double> cpu(vehicles.size(), 0.0);
  std::vector<Vec3> bodies(vehicles.size());
  r.min_separation_m = std::numeric_limits<double>::infinity();
  const double end = kBootWallS + scenario.runtime.timeout_wall_s;
  for (long tick = 0; now < end;
       ++tick, now = kBootWallS + static_cast<double>(tick) * options.tick_wall_s) {
    bool all = true;
    for (std::size_t i = 0; i < vehicles.size(); ++i) {
      vehicles[i]->heartbeat(now, 0.0);
      // Offset by the index, so slow vehicles do not all step on the same tick.
      if ((tick + static_cast<long>(i)) % loop_ticks[i] == 0) {
        const double t0 = threadCpu_s();
        vehicles[i]->step(now);
        cpu[i] += threadCpu_s() - t0;
      }
      all = all && vehicles[i]->finished();
    }
    for (std::size_t i = 0; i < vehicles.size(); ++i) bodies[i] = vehicles[i]->bodyPosition(now);
    for (std::size_t i = 0; i < bodies.size(); ++i) {
      for (std::size_t j = i + 1; j < bodies.size(); ++j) {
        const double d = (bodies[i] - bodies[j]).norm();
        if (d < r.min_separation_m) {
          r.min_separation_m = d;
          r.min_separation_at_s = now - kBootWallS;
          r.closest = {scenario.vehicles[i].id, scenario.vehicles[j].id};
        }
      }
    }
    if (all) break;
  }
  r.end_s = now - kBootWallS;
  double cpu_sum = 0.0;
  for (std::size_t i = 0; i < vehicles.size(); ++i) {
    const VehicleSummary s = vehicles[i]->summary();
    cpu_sum += cpu[i];
    if (s.launch_time_s > 0.0) {
      r.last_launch_s = std::max(r.last_launch_s, s.launch_time_s - kBootWallS);
    }
    if (vehicles[i]->phase() == msg::Phase::kArrived) {
      ++r.arrived;
    } else {
      const std::string why = vehicles[i]->failureReason();
      r.failures.push_back("vehicle " + std::to_string(scenario.vehicles[i].id.value()) + ": " +
                           (why.empty() ? std::string("did not arrive") : why));
    }
  }
  r.cpu_per_vehicle_s = vehicles.empty() ? 0.0 : cpu_sum / static_cast<double>(vehicles.size());
  return r;
}

}  // namespace swarm::agent
