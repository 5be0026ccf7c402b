/// Issue 15: a real local corridor5 swarm (five swarm_agent processes and swarm_monitor over
/// Fast DDS) while swarm_hostile, a participant that is not a member, sends malformed samples,
/// a flood, vehicle 99 parking on vehicle 3's path for longer than the flights, ids 0 and 109, and
/// a spoofed vehicle 3 with higher revisions. Every vehicle arrives without collision, everything
/// hostile is counted, and the monitor's record holds only what the real vehicles published.

#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <sstream>
#include <thread>

#include "runtime_test_util.h"
#include "swarm/process/child_process.h"

namespace {

using swarm::VehicleId;
using swarm::process::ChildProcess;
using swarm::test::readFile;
using swarm::test::waitFor;
using swarm::test::waitForLog;

const std::string kBin = SWARM_BIN_DIR;
const std::string kCorridor = std::string(SWARM_SOURCE_DIR) + "/configs/scenarios/corridor5.yaml";
constexpr int kDomain = 68;
constexpr int kSpoofed = 3;
/// swarm_hostile's --duration-s, longer than any run: it stops when the test has seen the swarm
/// land and sends it SIGTERM.
constexpr int kHostileSeconds = 300;
/// The flood's rate: the attack wrote 37,950 trajectories of 4,096 points in 20 s.
constexpr int kFloodHz = 1900;
/// swarm_hostile's marks: spoofed revisions and knots start at these.
constexpr std::uint64_t kSpoofRevisionBase = 1000000;
constexpr double kSpoofKnotStart = 500.0;

/// The number after `key` in a vehicle's closing summary line, or -1.
long summaryCount(const std::string& out, const std::string& key) {
  std::smatch m;
  if (!std::regex_search(out, m, std::regex(key + " ([0-9]+)"))) return -1;
  return std::stol(m[1]);
}

TEST(HostilePeers, SwarmArrivesAndTheRecordHoldsOnlyTheRealVehicles) {
  const std::string dir = swarm::test::freshDir("swarm_hostile", "corridor5");
  const std::string domain = std::to_string(kDomain);
  ChildProcess monitor({kBin + "/swarm_monitor", "--config", kCorridor, "--out", dir, "--domain",
                        domain, "--timeout", "110"},
                       {dir + "/monitor.out", dir + "/monitor.log"});
  std::map<int, std::unique_ptr<ChildProcess>> agents;
  const auto log = [&](int id) { return dir + "/vehicle_" + std::to_string(id) + ".log"; };
  for (int id = 1; id <= 5; ++id) {
    const std::string base = dir + "/vehicle_" + std::to_string(id);
    agents[id] = std::make_unique<ChildProcess>(
        std::vector<std::string>{kBin + "/swarm_agent", "--config", kCorridor, "--id",
                                 std::to_string(id), "--domain", domain},
        swarm::process::ChildOptions{base + ".out", base + ".log"});
  }
  // Once vehicle 3 has published (and been heard), a second writer claims its id.
  ASSERT_TRUE(waitForLog(log(kSpoofed), "planned", 60)) << readFile(log(kSpoofed));
  std::this_thread::sleep_for(std::chrono::seconds(1));
  // Vehicle 99 parks on vehicle 3's way from the tunnel to its goal (33, 8, 3) and stays there,
  // publishing, until after every vehicle has landed (the test then stops it): waiting for it to
  // leave cannot help, going around it must (issue 15 item 1).
  ChildProcess hostile(
      {kBin + "/swarm_hostile", "--domain", domain, "--duration-s", std::to_string(kHostileSeconds),
       "--park", "30,8,3", "--flood-hz", std::to_string(kFloodHz)},
      {dir + "/hostile.out", dir + "/hostile.log"});

  for (auto& [id, a] : agents) EXPECT_EQ(waitFor(*a, 110), 0) << "vehicle " << id;
  EXPECT_FALSE(hostile.poll().has_value()) << "vehicle 99 left before the swarm had landed";
  EXPECT_EQ(waitFor(monitor, 40), 0) << readFile(dir + "/monitor.log");
  hostile.signal(SIGTERM);
  EXPECT_EQ(waitFor(hostile, 30), 0) << readFile(dir + "/hostile.log");
  const std::string hostile_out = readFile(dir + "/hostile.out");
  ASSERT_NE(hostile_out.find("\"event\":\"done\""), std::string::npos) << hostile_out;
  // The flood went out at its rate: kFloodHz per second of ticks (20 a second).
  const nlohmann::json done = nlohmann::json::parse(hostile_out.substr(hostile_out.rfind("{")));
  EXPECT_GE(done.value("flood", 0), 0.9 * kFloodHz * done.value("stranger_99_trajectory", 0) / 20.0)
      << hostile_out;

  const swarm::monitor::RunReport r = swarm::monitor::loadRunReport(dir + "/report.json");
  EXPECT_EQ(r.arrived, 5);
  EXPECT_EQ(r.collisions, 0);
  EXPECT_EQ(r.separation_violations, 0);
  std::set<VehicleId> recorded;
  for (const auto& [id, v] : r.per_vehicle) recorded.insert(id);
  EXPECT_EQ(recorded, (std::set<VehicleId>{VehicleId(1), VehicleId(2), VehicleId(3), VehicleId(4),
                                           VehicleId(5)}));
  // Counted: malformed (validators and decoding), strangers, the second writer.
  EXPECT_GT(r.rejected_messages, 0u);
  EXPECT_GT(r.undecodable_messages, 0u);
  EXPECT_GT(r.unknown_vehicle_messages, 0u);
  EXPECT_GT(r.duplicate_writer_messages, 0u);
  ASSERT_FALSE(r.duplicate_writers.empty());
  for (const swarm::monitor::DuplicateWriter& d : r.duplicate_writers) {
    EXPECT_EQ(d.vehicle, VehicleId(kSpoofed));
    EXPECT_FALSE(d.sender.empty());
    EXPECT_FALSE(d.bound_sender.empty());
    EXPECT_NE(d.sender.rfind(d.bound_sender, 0), 0u) << "not the bound participant's writer";
  }
  bool named_writer = false;
  for (const auto& [sender, n] : r.dropped_messages.by_sender) {
    named_writer |= sender.find("(writer ") != std::string::npos;
  }
  EXPECT_TRUE(named_writer) << "dropped samples are listed with their writer GUID";
  // Rejected and unknown-vehicle samples are listed apart, each with its sender: the malformed
  // samples (id 77) among the rejected, ids 0, 99 and 109 among the unknown.
  std::set<std::uint32_t> rejected_ids, unknown_ids;
  for (const swarm::monitor::DroppedSender& d : r.rejected_senders) {
    rejected_ids.insert(d.id);
    if (d.kind != "obstacle") EXPECT_FALSE(d.sender.empty()) << "rejected, id " << d.id;
  }
  for (const swarm::monitor::DroppedSender& d : r.unknown_vehicle_senders) {
    unknown_ids.insert(d.id);
    EXPECT_FALSE(d.sender.empty()) << "unknown, id " << d.id;
    EXPECT_TRUE(d.id == 0 || d.id > 5) << d.id;
  }
  EXPECT_TRUE(rejected_ids.count(77));
  for (std::uint32_t id : {0u, 99u, 109u}) EXPECT_TRUE(unknown_ids.count(id)) << id;

  // The record: nothing of the spoof, no stranger, no stranger in any heard list.
  const swarm::monitor::VehicleReport& v3 = r.per_vehicle.at(VehicleId(kSpoofed));
  ASSERT_TRUE(v3.timing);
  EXPECT_LT(v3.timing->knots_final.front(), kSpoofKnotStart);
  std::istringstream recording(readFile(dir + "/recording.jsonl"));
  int trajectory_lines = 0;
  for (std::string line; std::getline(recording, line);) {
    const nlohmann::json j = nlohmann::json::parse(line);
    const std::string type = j.at("type");
    if (type == "trajectory") {
      ++trajectory_lines;
      EXPECT_LT(j.at("revision").get<std::uint64_t>(), kSpoofRevisionBase) << line;
      EXPECT_LT(j.at("knots").front().get<double>(), kSpoofKnotStart) << line;
      EXPECT_GE(j.at("vehicle").get<int>(), 1);
      EXPECT_LE(j.at("vehicle").get<int>(), 5);
    } else if (type == "state") {
      EXPECT_LT(j.at("revision").get<std::uint64_t>(), kSpoofRevisionBase)
          << "a spoofed state: " << line;
      for (const auto& h : j.at("heard")) {
        EXPECT_TRUE(h.get<int>() >= 1 && h.get<int>() <= 5) << "heard a stranger: " << line;
      }
    }
  }
  EXPECT_EQ(static_cast<std::uint64_t>(trajectory_lines), r.trajectory_messages);

  // Every vehicle counted strangers and malformed samples; all but the spoofed one refused the
  // second writer (vehicle 3 hears nothing of its own id: its transport never binds it, its peer
  // table rejects it).
  for (int id = 1; id <= 5; ++id) {
    const std::string out = readFile(dir + "/vehicle_" + std::to_string(id) + ".out");
    EXPECT_GT(summaryCount(out, "unknown_vehicle"), 0) << out;
    // The malformed samples (id 77) pass its validators first, as the monitor's.
    EXPECT_GT(summaryCount(out, "rejected"), 0) << out;
    EXPECT_NE(readFile(log(id)).find("dropped trajectory from vehicle 77"), std::string::npos);
    EXPECT_NE(readFile(log(id)).find("not a member of this swarm"), std::string::npos);
    if (id == kSpoofed) continue;
    EXPECT_GT(summaryCount(out, "duplicate_writer"), 0) << out;
    EXPECT_NE(readFile(log(id)).find("two writers claim vehicle 3"), std::string::npos);
  }
}

}  // namespace
