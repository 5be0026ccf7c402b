/// Issue 15: a second vendor reads the swarm's wire. During a real corridor5 run (swarm_launch:
/// five swarm_agent processes and swarm_monitor over Fast DDS), cyclone_reader (Eclipse Cyclone
/// DDS 0.10, types from Cyclone's own idlc on idl/swarm.idl) decodes the trajectory and state
/// topics. Each vehicle's last trajectory it decoded is bit for bit what the monitor recorded
/// for that revision, and every state it decoded is well formed.

#include <gtest/gtest.h>

#include <cmath>
#include <csignal>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "runtime_test_util.h"
#include "swarm/process/child_process.h"

namespace {

using swarm::process::ChildProcess;
using swarm::test::jsonLines;
using swarm::test::readFile;
using swarm::test::waitFor;

const std::string kBin = SWARM_BIN_DIR;
const std::string kCorridor = std::string(SWARM_SOURCE_DIR) + "/configs/scenarios/corridor5.yaml";
constexpr int kDomain = 94;

TEST(CycloneInterop, SecondVendorDecodesTrajectoriesAndStatesBitForBit) {
  const std::string dir = swarm::test::freshDir("cyclone_interop", "corridor5");
  ChildProcess reader({kBin + "/cyclone_reader", std::to_string(kDomain), "300"},
                      {dir + "/cyclone.out", dir + "/cyclone.err"});
  ASSERT_TRUE(swarm::test::waitForLog(dir + "/cyclone.out", "started", 30))
      << readFile(dir + "/cyclone.err");
  ChildProcess swarm_run({kBin + "/swarm_launch", kCorridor, "--out", dir + "/run", "--domain",
                          std::to_string(kDomain), "--plain"},
                         {dir + "/launch.out", dir + "/launch.err"});
  ASSERT_EQ(waitFor(swarm_run, 200), 0) << readFile(dir + "/launch.err");
  reader.signal(SIGTERM);
  ASSERT_EQ(waitFor(reader, 30), 0) << readFile(dir + "/cyclone.err");

  // What the monitor (Fast DDS) recorded: each vehicle's trajectories by revision.
  std::map<std::uint32_t, std::map<std::uint32_t, nlohmann::json>> recorded;
  for (const nlohmann::json& j : jsonLines(dir + "/run/recording.jsonl")) {
    if (j.value("type", "") == "trajectory") {
      recorded[j.at("vehicle").get<std::uint32_t>()][j.at("revision").get<std::uint32_t>()] = j;
    }
  }
  ASSERT_EQ(recorded.size(), 5u);

  std::map<std::uint32_t, nlohmann::json> last_trajectory;
  std::map<std::uint32_t, int> states;
  for (const nlohmann::json& j : jsonLines(dir + "/cyclone.out")) {
    const std::string topic = j.value("topic", "");
    if (topic == "trajectory") {
      EXPECT_EQ(j.at("format_version"), 3) << j.dump();
      EXPECT_EQ(j.at("degree"), 3) << j.dump();
      EXPECT_EQ(j.at("knots").size(), j.at("control_points").size() + 4) << j.dump();
      last_trajectory[j.at("vehicle").get<std::uint32_t>()] = j;
    } else if (topic == "state") {
      const std::uint32_t v = j.at("vehicle").get<std::uint32_t>();
      EXPECT_TRUE(v >= 1 && v <= 5) << j.dump();
      EXPECT_EQ(j.at("format_version"), 3) << j.dump();
      EXPECT_LE(j.at("phase").get<int>(), 5) << j.dump();
      for (const auto& c : j.at("position")) EXPECT_TRUE(std::isfinite(c.get<double>()));
      const std::vector<std::uint32_t> heard = j.at("heard");
      for (std::size_t i = 1; i < heard.size(); ++i) EXPECT_LT(heard[i - 1], heard[i]);
      ++states[v];
    }
  }
  for (std::uint32_t v = 1; v <= 5; ++v) {
    EXPECT_GT(states[v], 0) << "no state of vehicle " << v << " decoded";
    ASSERT_TRUE(last_trajectory.count(v)) << "no trajectory of vehicle " << v << " decoded";
    const nlohmann::json& mine = last_trajectory.at(v);
    const std::uint32_t revision = mine.at("revision");
    // Reliable and latched: the last revision a vehicle published reaches this reader too.
    EXPECT_EQ(revision, recorded.at(v).rbegin()->first) << "vehicle " << v;
    ASSERT_TRUE(recorded.at(v).count(revision)) << "vehicle " << v << " revision " << revision;
    const nlohmann::json& theirs = recorded.at(v).at(revision);
    EXPECT_EQ(mine.at("knots"), theirs.at("knots")) << "vehicle " << v;
    EXPECT_EQ(mine.at("control_points"), theirs.at("control_points")) << "vehicle " << v;
    EXPECT_EQ(mine.at("start_wall_s"), theirs.at("start_time_s")) << "vehicle " << v;
    EXPECT_EQ(mine.at("time_scale"), theirs.at("time_scale")) << "vehicle " << v;
    EXPECT_EQ(mine.at("roadmap_digest"), theirs.at("roadmap_digest")) << "vehicle " << v;
    // The wire's status octet (idl/swarm.idl) against the recording's name of it.
    const std::vector<std::string> status_names = {"negotiating", "committed", "failed", "holding"};
    ASSERT_LT(mine.at("status").get<std::size_t>(), status_names.size()) << mine.dump();
    EXPECT_EQ(status_names[mine.at("status").get<std::size_t>()], theirs.at("status"))
        << "vehicle " << v;
  }
}

}  // namespace
