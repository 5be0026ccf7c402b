/// The whole swarm's logic in one process (agent/swarm_simulation.h) on slow loops: a loaded
/// machine must cost time, never arrivals or separation.

#include "swarm/agent/swarm_simulation.h"

#include <gtest/gtest.h>

#include <string>

#include "swarm/config/scenario.h"

namespace swarm::agent {
namespace {

config::Scenario scenario(const std::string& name) {
  return config::loadScenario(std::string(SWARM_SOURCE_DIR) + "/configs/scenarios/" + name +
                              ".yaml");
}

void expectAllHomeAndApart(const config::Scenario& s, const SimulationResult& r,
                           const std::string& what) {
  EXPECT_EQ(r.arrived, r.vehicles) << what << ": " << (r.failures.empty() ? "" : r.failures[0]);
  EXPECT_GE(r.min_separation_m, s.separation_m - 1e-3)
      << what << ": vehicles " << r.closest.first.value() << " and " << r.closest.second.value()
      << " at " << r.min_separation_at_s << " s";
}

/// swarm64 at its own time scale, every loop at full rate and then each vehicle on a loop of up
/// to a second (one twentieth of the rate): the swarm64 real-process runs saw state delays of
/// 0.5 s and more on 2 cores. Before the bus stamped state arrivals, a slow poller read its
/// own lateness as a clock offset, widened the separation to 5 m and relaunched until its
/// timeout.
TEST(SwarmSimulation, Swarm64ArrivesApartOnLoopsUpToASecond) {
  const config::Scenario s = scenario("swarm64");
  for (const int ticks : {1, 20}) {
    SimulationOptions o;
    o.max_loop_ticks = ticks;
    const SimulationResult r = simulateSwarm(s, o);
    expectAllHomeAndApart(s, r, "loops up to " + std::to_string(ticks) + " ticks");
    EXPECT_LE(r.last_launch_s, 60.0) << ticks;
  }
}

/// swarm64 at ten times real time on loops of up to a second: a second of loop is ten of flight.
/// Vehicle 48 stopped at its start, routed around vehicle 8 parked on its way to resume, into
/// vehicle 24 parked beside it (not on the stop's path, so not a region to route around), and
/// never resumed.
TEST(SwarmSimulation, Swarm64AtTenTimesRealTimeResumesAroundEveryParkedVehicle) {
  config::Scenario s = scenario("swarm64");
  s.runtime.time_scale = 10.0;
  SimulationOptions o;
  o.max_loop_ticks = 20;
  expectAllHomeAndApart(s, simulateSwarm(s, o), "at 10x");
}

/// The standard cases of other kinds on slow loops.
TEST(SwarmSimulation, SwapsAndCrossingsArriveApartOnSlowLoops) {
  for (const char* name : {"antipodal8_open", "antipodal24_pillar", "forest_crossing12",
                           "corridor5", "headon_open2", "parked_bypass5"}) {
    const config::Scenario s = scenario(name);
    SimulationOptions o;
    o.max_loop_ticks = 10;
    expectAllHomeAndApart(s, simulateSwarm(s, o), name);
  }
}

TEST(SwarmSimulation, BadOptionsAreNamed) {
  SimulationOptions o;
  o.max_loop_ticks = 0;
  EXPECT_THROW(o.validate(), std::invalid_argument);
  o = SimulationOptions{};
  o.tick_wall_s = -1.0;
  EXPECT_THROW(o.validate(), std::invalid_argument);
}

}  // namespace
}  // namespace swarm::agent
