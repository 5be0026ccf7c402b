/// The swarm as users run it: separate swarm_agent processes and the monitor over Fast DDS.

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <thread>

#include "runtime_test_util.h"
#include "swarm/config/scenario.h"
#include "swarm/process/child_process.h"

namespace {

using swarm::process::ChildProcess;
using swarm::test::readFile;
using swarm::test::waitFor;

std::string freshDir(const std::string& name) {
  return swarm::test::freshDir("swarm_runtime", name);
}

const std::string kBin = SWARM_BIN_DIR;
const std::string kScenarios = std::string(SWARM_SOURCE_DIR) + "/configs/scenarios/";

swarm::monitor::RunReport readReport(const std::string& dir) {
  return swarm::monitor::loadRunReport(dir + "/report.json");
}

int launch(const std::string& scenario, const std::string& dir, int domain, double timeout_s) {
  ChildProcess p({kBin + "/swarm_launch", kScenarios + scenario, "--out", dir, "--domain",
                  std::to_string(domain), "--plain"},
                 swarm::process::ChildOptions{dir + "/launch.out", dir + "/launch.err"});
  return waitFor(p, timeout_s);
}

/// Vehicles that were time-scaled, from their own closing lines ("stretch S, delay D s"): only
/// the vehicle knows its unscaled plan (the monitor may join after the first revisions).
int rescaledVehicles(const std::string& dir, int vehicles) {
  const std::regex summary(R"(stretch ([0-9.e+-]+), delay ([0-9.e+-]+) s)");
  int n = 0;
  for (int id = 1; id <= vehicles; ++id) {
    const std::string out = readFile(dir + "/vehicle_" + std::to_string(id) + ".out");
    std::smatch m;
    EXPECT_TRUE(std::regex_search(out, m, summary)) << "vehicle " << id << ": " << out;
    if (!m.empty()) n += std::stod(m[1]) > 1.0 || std::stod(m[2]) > 0.0;
  }
  return n;
}

void expectSafeCompletion(const swarm::monitor::RunReport& r, int vehicles) {
  EXPECT_EQ(r.vehicles, static_cast<std::uint64_t>(vehicles));
  EXPECT_EQ(r.arrived, vehicles);
  EXPECT_EQ(r.collisions, 0);
  EXPECT_EQ(r.separation_violations, 0);
  EXPECT_GE(r.min_separation_m.value(), r.required_separation_m);
  EXPECT_TRUE(r.roadmap_digests_equal);
  EXPECT_GE(r.min_obstacle_clearance_m.value(), r.safety_distance_m);
}

TEST(SwarmRuntime, Corridor5AllArriveSafelyWithRescaledKnots) {
  const std::string dir = freshDir("corridor5");
  ASSERT_EQ(launch("corridor5.yaml", dir, 41, 300), 0) << readFile(dir + "/launch.err");
  const swarm::monitor::RunReport r = readReport(dir);
  expectSafeCompletion(r, 5);
  EXPECT_GE(rescaledVehicles(dir, 5), 1) << "the scenario must really contain conflicts";
  // Only control points and knots on the wire: at least 50x smaller than 50 Hz positions.
  EXPECT_GE(r.dense_equivalent_bytes_mean, 50.0 * r.trajectory_bytes_mean);
  EXPECT_NE(readFile(dir + "/launch.out").find("5/5 arrived"), std::string::npos);
}

TEST(SwarmRuntime, HeadOnTunnelOneVehicleWaits) {
  const std::string dir = freshDir("headon2");
  ASSERT_EQ(launch("headon2.yaml", dir, 42, 300), 0) << readFile(dir + "/launch.err");
  const swarm::monitor::RunReport r = readReport(dir);
  expectSafeCompletion(r, 2);
  EXPECT_GE(rescaledVehicles(dir, 2), 1);
}

TEST(SwarmRuntime, Swarm16AllArriveSafely) {
  const std::string dir = freshDir("swarm16");
  ASSERT_EQ(launch("swarm16.yaml", dir, 43, 500), 0) << readFile(dir + "/launch.err");
  const swarm::monitor::RunReport r = readReport(dir);
  expectSafeCompletion(r, 16);
  EXPECT_GE(rescaledVehicles(dir, 16), 1);
}

/// The thesis's first experiment flown as a real local swarm: its §3.2 spline over [0, 10] and its
/// knot shift end with exactly Table 4-1's knot vectors in the monitor's record, all apart.
TEST(SwarmRuntime, ThesisTable41FliesWithTheTablesKnots) {
  const std::string dir = freshDir("thesis_table41");
  ASSERT_EQ(launch("thesis_table41.yaml", dir, 66, 120), 0) << readFile(dir + "/launch.err");
  const swarm::monitor::RunReport r = readReport(dir);
  // Open space: no obstacle clearance to report.
  EXPECT_EQ(r.arrived, 5);
  EXPECT_EQ(r.collisions, 0);
  EXPECT_EQ(r.separation_violations, 0);
  EXPECT_GE(r.min_separation_m.value(), r.required_separation_m);
  EXPECT_TRUE(r.roadmap_digests_equal);
  const swarm::config::Scenario scenario =
      swarm::config::loadScenario(kScenarios + "thesis_table41.yaml");
  ASSERT_EQ(r.per_vehicle.size(), 5u);
  for (const auto& [id, v] : r.per_vehicle) {
    ASSERT_TRUE(v.timing) << "vehicle " << id.value();
    EXPECT_TRUE(scenario.reference.matches(id, v.timing->knots_final))
        << "vehicle " << id.value() << ": last knot " << v.timing->knots_final.back();
  }
}

/// Label "long" (not in the default suite): the 32-vehicle swarm through swarm_launch, so a
/// regression at scale (issue 12: 2/32 arrived) is caught. The exit status is expected rather
/// than asserted so that a failed run still reports what the monitor counted.
TEST(SwarmRuntimeLong, Swarm32AllArriveSafely) {
  const std::string dir = freshDir("swarm32");
  EXPECT_EQ(launch("swarm32.yaml", dir, 59, 840), 0) << readFile(dir + "/launch.err");
  expectSafeCompletion(readReport(dir), 32);
}

class GridPlannerSwarm : public ::testing::TestWithParam<std::pair<const char*, int>> {};

TEST_P(GridPlannerSwarm, Corridor5FliesWithTheGridPlanner) {
  const auto [planner, domain] = GetParam();
  const std::string dir = freshDir(std::string("corridor5_") + planner);
  ASSERT_EQ(launch(std::string("corridor5_") + planner + ".yaml", dir, domain, 300), 0)
      << readFile(dir + "/launch.err");
  expectSafeCompletion(readReport(dir), 5);
}

INSTANTIATE_TEST_SUITE_P(Planners, GridPlannerSwarm,
                         ::testing::Values(std::make_pair("jps", 48),
                                           std::make_pair("tdc_jps", 49)),
                         [](const auto& info) { return std::string(info.param.first); });

/// Monitor plus agents started one by one, for the tests that need control over each process.
struct ManualSwarm {
  std::string dir;
  int domain;
  std::string scenario_path;
  std::unique_ptr<ChildProcess> monitor;
  std::vector<std::unique_ptr<ChildProcess>> agents;

  ManualSwarm(std::string d, int dom, std::string scenario)
      : dir(std::move(d)), domain(dom), scenario_path(std::move(scenario)) {
    monitor = std::make_unique<ChildProcess>(
        std::vector<std::string>{kBin + "/swarm_monitor", "--config", scenario_path, "--out", dir,
                                 "--domain", std::to_string(domain), "--timeout", "200"},
        swarm::process::ChildOptions{dir + "/monitor.out", dir + "/monitor.log"});
  }
  ChildProcess& start(int id, const std::string& config = "") {
    const std::string cfg = config.empty() ? scenario_path : config;
    agents.push_back(std::make_unique<ChildProcess>(
        std::vector<std::string>{kBin + "/swarm_agent", "--config", cfg, "--id", std::to_string(id),
                                 "--domain", std::to_string(domain), "--log-level", "debug"},
        swarm::process::ChildOptions{dir + "/vehicle_" + std::to_string(id) + ".out",
                                     dir + "/vehicle_" + std::to_string(id) + ".log"}));
    return *agents.back();
  }
};

TEST(SwarmRuntime, LateJoinerReceivesEveryTrajectoryAndFitsIn) {
  const std::string dir = freshDir("late");
  ManualSwarm s(dir, 44, kScenarios + "corridor5.yaml");
  for (int id = 1; id <= 4; ++id) s.start(id);
  // Wait until the first four are flying (their logs say so), then start vehicle 5.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  int flying = 0;
  while (flying < 4 && std::chrono::steady_clock::now() < deadline) {
    flying = 0;
    for (int id = 1; id <= 4; ++id) {
      flying += readFile(dir + "/vehicle_" + std::to_string(id) + ".log").find("launching") !=
                std::string::npos;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  ASSERT_EQ(flying, 4);
  s.start(5);
  for (auto& a : s.agents) EXPECT_EQ(waitFor(*a, 200), 0);
  EXPECT_EQ(waitFor(*s.monitor, 60), 0);
  const std::string log5 = readFile(dir + "/vehicle_5.log");
  for (int id = 1; id <= 4; ++id) {
    EXPECT_NE(log5.find("trajectory of vehicle " + std::to_string(id) + " revision"),
              std::string::npos)
        << "late joiner never received vehicle " << id;
  }
  const swarm::monitor::RunReport r = readReport(dir);
  expectSafeCompletion(r, 5);
  EXPECT_GT(r.per_vehicle.at(swarm::VehicleId(5)).timing.value().knots_final.size(), 0u);
}

TEST(SwarmRuntime, VehicleWithDifferentSeedIsDetected) {
  const std::string dir = freshDir("seed");
  const std::string odd = dir + "/corridor5_seed7.yaml";
  std::ofstream(odd) << std::regex_replace(readFile(kScenarios + "corridor5.yaml"),
                                           std::regex("seed: 42"), "seed: 7");
  ManualSwarm s(dir, 45, kScenarios + "corridor5.yaml");
  for (int id = 1; id <= 4; ++id) s.start(id);
  s.start(5, odd);
  for (auto& a : s.agents) waitFor(*a, 200);
  waitFor(*s.monitor, 60);
  for (int id = 1; id <= 4; ++id) {
    const std::string log = readFile(dir + "/vehicle_" + std::to_string(id) + ".log");
    EXPECT_NE(log.find("ROADMAP DIGEST MISMATCH: vehicle 5"), std::string::npos)
        << "vehicle " << id;
  }
  const swarm::monitor::RunReport r = readReport(dir);
  EXPECT_FALSE(r.roadmap_digests_equal);
  EXPECT_EQ(r.roadmap_digests.size(), 2u);
  EXPECT_EQ(r.arrived, 5);
  EXPECT_EQ(r.collisions, 0);
  EXPECT_EQ(r.separation_violations, 0);
}

}  // namespace
