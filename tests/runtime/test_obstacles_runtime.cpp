/// swarm_obstacles as users run it: the injector, the monitor and a vehicle as separate
/// processes over Fast DDS; the recording must hold the scripted obstacles where the script puts
/// them at their observation times, and their withdrawals after they vanish.

#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "runtime_test_util.h"
#include "swarm/process/child_process.h"

namespace {

using swarm::process::ChildProcess;
using swarm::test::readFile;
using swarm::test::waitFor;

std::string freshDir(const std::string& name) {
  return swarm::test::freshDir("swarm_obstacles", name);
}

const std::string kBin = SWARM_BIN_DIR;
const std::string kHere = std::string(SWARM_SOURCE_DIR) + "/tests/runtime/";

std::vector<nlohmann::json> recordingLines(const std::string& dir, const std::string& type) {
  std::vector<nlohmann::json> v;
  std::ifstream in(dir + "/recording.jsonl");
  for (std::string l; std::getline(in, l);) {
    auto j = nlohmann::json::parse(l);
    if (j["type"] == type) v.push_back(std::move(j));
  }
  return v;
}

double x(const nlohmann::json& v, int i) { return v.at(i).get<double>(); }

// The script of tests/runtime/obstacles_replay.yaml, written out by hand.
constexpr double kTimeScale = 4.0;
constexpr double kDynamicAppearS = 1.0, kDynamicVanishS = 6.0;  // simulated seconds
constexpr double kStaticAppearS = 2.0, kStaticVanishS = 5.0;

TEST(ObstaclesRuntime, RecordedObstaclesFollowTheScript) {
  const std::string dir = freshDir("replay");
  const std::string scenario = kHere + "obstacles_replay.yaml";
  const std::string domain = "50";
  ChildProcess monitor({kBin + "/swarm_monitor", "--config", scenario, "--out", dir, "--domain",
                        domain, "--timeout", "90"},
                       swarm::process::ChildOptions{"", dir + "/monitor.log"});
  bool ready = false;
  for (int i = 0; i < 600 && !ready && !monitor.poll(); ++i) {
    for (const std::string& l : monitor.readLines()) ready |= l == "ready";
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  ASSERT_TRUE(ready) << readFile(dir + "/monitor.log");
  ChildProcess obstacles(
      {kBin + "/swarm_obstacles", "--config", scenario, "--domain", domain, "--log-level", "info"},
      swarm::process::ChildOptions{dir + "/obstacles.out", dir + "/obstacles.log"});
  ChildProcess agent({kBin + "/swarm_agent", "--config", scenario, "--id", "1", "--domain", domain},
                     swarm::process::ChildOptions{dir + "/vehicle_1.out", dir + "/vehicle_1.log"});
  EXPECT_EQ(waitFor(agent, 90), 0) << readFile(dir + "/vehicle_1.log");
  EXPECT_EQ(waitFor(obstacles, 30), 0) << "it exits by itself once every obstacle vanished\n"
                                       << readFile(dir + "/obstacles.log");
  EXPECT_EQ(waitFor(monitor, 30), 0) << readFile(dir + "/monitor.log");

  double epoch = std::numeric_limits<double>::infinity();
  for (const auto& t : recordingLines(dir, "trajectory")) {
    if (t["status"] == "committed") epoch = std::min(epoch, t["launch_time_s"].get<double>());
  }
  ASSERT_TRUE(std::isfinite(epoch)) << "no committed trajectory recorded";

  int dynamic_updates = 0, static_updates = 0, dynamic_withdrawn = 0, static_withdrawn = 0;
  for (const auto& o : recordingLines(dir, "obstacle")) {
    const double t = o["observed_time_s"].get<double>();
    const bool withdrawn = o["withdrawn"].get<bool>();
    const auto& p = o["position"];
    if (o["id"] == 10) {
      const double appear = epoch + kDynamicAppearS / kTimeScale;
      const double vanish = epoch + kDynamicVanishS / kTimeScale;
      EXPECT_EQ(o["kind"], "dynamic");
      EXPECT_NEAR(x(o["size"], 0), 0.3, 1e-12);
      // Centre (5,8,4) moving +x at 1 m per simulated second from its appearance on.
      const double moved = (std::min(t, vanish) - appear) * kTimeScale;
      EXPECT_NEAR(x(p, 0), 5.0 + moved, 1e-6) << o.dump();
      EXPECT_NEAR(x(p, 1), 8.0, 1e-6);
      EXPECT_NEAR(x(p, 2), 4.0, 1e-6);
      if (withdrawn) {
        ++dynamic_withdrawn;
        EXPECT_GE(t, vanish);
        EXPECT_NEAR(x(p, 0), 10.0, 1e-6) << "withdrawn where it vanished";
      } else {
        ++dynamic_updates;
        EXPECT_GE(t, appear);
        EXPECT_LT(t, vanish);
        EXPECT_NEAR(x(o["velocity"], 0), 1.0, 1e-12);
      }
    } else {
      ASSERT_EQ(o["id"], 11) << o.dump();
      EXPECT_EQ(o["kind"], "static");
      // Box 14..15 x 6..7 x 0..1: centre and half extents.
      EXPECT_NEAR(x(p, 0), 14.5, 1e-6);
      EXPECT_NEAR(x(p, 1), 6.5, 1e-6);
      EXPECT_NEAR(x(p, 2), 0.5, 1e-6);
      for (int i = 0; i < 3; ++i) EXPECT_NEAR(x(o["size"], i), 0.5, 1e-12);
      if (withdrawn) {
        ++static_withdrawn;
        EXPECT_GE(t, epoch + kStaticVanishS / kTimeScale);
      } else {
        ++static_updates;
        EXPECT_GE(t, epoch + kStaticAppearS / kTimeScale);
        EXPECT_LT(t, epoch + kStaticVanishS / kTimeScale);
      }
    }
  }
  // 1.25 wall seconds at 10 Hz: about 12 updates; the reliable topic delivers them all.
  EXPECT_GE(dynamic_updates, 8);
  EXPECT_EQ(static_updates, 1) << "a static obstacle is published once";
  EXPECT_EQ(dynamic_withdrawn, 1);
  EXPECT_EQ(static_withdrawn, 1);

  const swarm::monitor::RunReport r = swarm::monitor::loadRunReport(dir + "/report.json");
  EXPECT_EQ(r.arrived, 1);
  EXPECT_EQ(r.collisions, 0);
  EXPECT_NEAR(r.launch_epoch_s.value(), epoch, 1e-9);
  const double d_safe = r.safety_distance_m;
  EXPECT_GE(r.min_obstacle_clearance_m.value(), d_safe);
  // The vehicle flew while both existed, so both have a clearance.
  EXPECT_GE(r.min_dynamic_obstacle_clearance_m.value(), d_safe);
  EXPECT_GE(r.obstacle_clearance_m.at(10).value(), d_safe);
  EXPECT_GE(r.obstacle_clearance_m.at(11).value(), d_safe);
  EXPECT_EQ(r.dropped_messages.total, 0u);
  EXPECT_TRUE(r.clock_offset_suspects.empty());
}

TEST(ObstaclesRuntime, SensedScenarioPublishesNothing) {
  const std::string dir = freshDir("sensed");
  ChildProcess p(
      {kBin + "/swarm_obstacles", "--config", kHere + "obstacles_sensed.yaml", "--domain", "51"},
      swarm::process::ChildOptions{dir + "/obstacles.out", dir + "/obstacles.log"});
  EXPECT_EQ(waitFor(p, 30), 0);
  EXPECT_NE(readFile(dir + "/obstacles.log").find("sensing.mode is sensed"), std::string::npos)
      << readFile(dir + "/obstacles.log");
}

TEST(ObstaclesRuntime, BrokenScenarioIsBadInputNamingTheField) {
  const std::string dir = freshDir("broken");
  std::string yaml = readFile(kHere + "obstacles_replay.yaml");
  const std::string good = "vanish_at_s: 6.0";
  yaml.replace(yaml.find(good), good.size(), "vanish_at_s: 0.5");
  std::ofstream(dir + "/broken.yaml") << yaml;
  ChildProcess p({kBin + "/swarm_obstacles", "--config", dir + "/broken.yaml", "--domain", "52"},
                 swarm::process::ChildOptions{dir + "/obstacles.out", dir + "/obstacles.log"});
  EXPECT_EQ(waitFor(p, 30), 3);
  const std::string err = readFile(dir + "/obstacles.log");
  EXPECT_NE(err.find("scripted_obstacles[0].vanish_at_s"), std::string::npos) << err;
  EXPECT_NE(err.find("must be after appear_at_s"), std::string::npos) << err;
}

}  // namespace
