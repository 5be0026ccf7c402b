/// The whole swarm's logic in one process (agent/swarm_simulation.h) on slow loops: a loaded
/// machine must cost time, never arrivals or separation.

#include "swarm/agent/swarm_simulation.h"

#include <gtest/gtest.h>

#include <yaml-cpp/yaml.h>

#include <string>

#include "corridor5_variants.h"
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

/// Every message 300 ms late, at the scenarios' own time scales (up to 1.5 s of flight), as
/// `swarm_launch --inject-delay-ms 300` delays packets: the clock estimate cannot tell that
/// latency from an offset, so the separation from moving peers widens by what they cover in it.
/// corridor5's twenty delay-sweep variants and the standard cases of other kinds must still all
/// arrive apart. Before a waiting peer was kept at the bare separation (certainAtRest), 1 m + the
/// doubt kept neighbours 1.4 m apart at their starts from ever launching: 1 of corridor5's 5
/// arrived here, 6 of 20 variants in full at 200 ms with real processes.
TEST(SwarmSimulation, ArrivesApartWithEveryMessage300msLate) {
  const YAML::Node base =
      YAML::LoadFile(std::string(SWARM_SOURCE_DIR) + "/configs/scenarios/corridor5.yaml");
  SimulationOptions o;
  o.latency_wall_s = 0.3;
  for (int v = 0; v < 20; ++v) {
    const config::Scenario s = config::parseScenario(
        YAML::Dump(swarm::testing::corridorVariant(base, v)), "corridor5_v" + std::to_string(v));
    expectAllHomeAndApart(s, simulateSwarm(s, o), s.name);
  }
  for (const char* name :
       {"headon_open2", "parked_bypass5", "antipodal8_open", "forest_crossing12", "swarm16"}) {
    const config::Scenario s = scenario(name);
    for (const int ticks : {1, 10}) {
      o.max_loop_ticks = ticks;
      expectAllHomeAndApart(s, simulateSwarm(s, o),
                            std::string(name) + " on loops up to " + std::to_string(ticks));
    }
  }
}

TEST(SwarmSimulation, BadOptionsAreNamed) {
  SimulationOptions o;
  o.max_loop_ticks = 0;
  EXPECT_THROW(o.validate(), std::invalid_argument);
  o = SimulationOptions{};
  o.tick_wall_s = -1.0;
  EXPECT_THROW(o.validate(), std::invalid_argument);
  o = SimulationOptions{};
  o.latency_wall_s = -0.1;
  EXPECT_THROW(o.validate(), std::invalid_argument);
}

}  // namespace
}  // namespace swarm::agent
