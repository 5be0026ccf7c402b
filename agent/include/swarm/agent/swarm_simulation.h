#pragma once
/// A whole swarm in one process on the in-memory bus, stepped on a simulated wall clock: the
/// negotiation and flight logic at scale, without middleware and without the machine's noise.
/// A loaded machine is emulated by loop periods: a vehicle whose loop period is k ticks steps
/// every k-th tick, while its heartbeat still beats every tick and the bus stamps each state's
/// arrival (as the DDS listener thread does), so a slow loop reads how old a state really is.
/// Deterministic: equal options give equal runs.

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "swarm/agent/log.h"
#include "swarm/agent/vehicle.h"
#include "swarm/config/scenario.h"

namespace swarm::agent {

/// Options of one simulated run.
struct SimulationOptions {
  double tick_wall_s = 0.05;  ///< the simulated wall clock's step
  /// Each vehicle's loop period is drawn uniformly from 1..max_loop_ticks ticks (1: every
  /// vehicle steps every tick).
  int max_loop_ticks = 1;
  std::uint32_t seed = 1;  ///< of the loop periods' draw
  /// Every message reaches the others this long after it was sent (InMemoryBus::setLatency).
  double latency_wall_s = 0.0;
  /// Throws std::invalid_argument naming the bad field and value.
  void validate() const;
};

/// What a simulated run measured. Times are wall seconds from the boot of every vehicle.
struct SimulationResult {
  std::size_t vehicles = 0;
  std::size_t arrived = 0;
  double last_launch_s = 0.0;  ///< when the last vehicle launched (agreement)
  double end_s = 0.0;          ///< when every vehicle had finished, or the timeout
  /// Least distance between two bodies at any tick, where, and which pair.
  double min_separation_m = 0.0;
  double min_separation_at_s = 0.0;
  std::pair<VehicleId, VehicleId> closest{VehicleId(0), VehicleId(0)};
  double cpu_per_vehicle_s = 0.0;     ///< thread CPU of the vehicles' steps, mean
  std::vector<std::string> failures;  ///< "vehicle N: why" of each that did not arrive
};

/// Runs the scenario's swarm until every vehicle finished or the scenario's timeout. `log`
/// receives each vehicle's lines prefixed by "<seconds> vehicle_<id> " (empty: dropped).
/// Vehicles share one world when the scenario scripts no obstacles (nothing changes it), else
/// each builds its own.
SimulationResult simulateSwarm(const config::Scenario& scenario, const SimulationOptions& options,
                               const LogFn& log = {});

}  // namespace swarm::agent
