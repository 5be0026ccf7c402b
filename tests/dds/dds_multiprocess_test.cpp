/// Real processes exchanging data over Fast DDS on this host: each test starts dds_probe
/// processes (and, for discovery-server mode, `fastdds discovery`) on its own domain, waits for
/// events with bounded deadlines, and kills what it started by PID.

#include <gtest/gtest.h>
#include <signal.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "swarm/process/child_process.h"

namespace swarm::dds {
namespace {

using namespace std::chrono_literals;
using nlohmann::json;
using swarm::process::ChildOptions;
using swarm::process::ChildProcess;

const std::string kProbe = std::string(SWARM_BIN_DIR) + "/dds_probe";
const std::string kProfiles = std::string(SWARM_SOURCE_DIR) + "/configs/dds/";

/// Removes shared-memory segments left by killed processes once all tests are done.
class ShmCleanEnvironment : public ::testing::Environment {
 public:
  void TearDown() override {
    if (std::system("fastdds shm clean >/dev/null 2>&1") != 0) {
      std::fprintf(stderr, "fastdds shm clean failed\n");
    }
  }
};
const auto* const kShmClean = ::testing::AddGlobalTestEnvironment(new ShmCleanEnvironment);

/// How these tests run their children: stdout piped, stderr and stdin inherited, SIGKILLed at
/// once if still running when the test ends.
ChildOptions probeOptions() {
  ChildOptions o;
  o.stdin_from_null = false;
  o.stop_grace_s = 0.0;
  return o;
}

/// A dds_probe on `domain` with extra arguments.
std::unique_ptr<ChildProcess> probe(int domain, std::vector<std::string> args) {
  std::vector<std::string> argv = {kProbe, "--domain", std::to_string(domain)};
  argv.insert(argv.end(), args.begin(), args.end());
  return std::make_unique<ChildProcess>(argv, probeOptions());
}

/// Matches a JSON line whose "event" equals `event`.
std::function<bool(const std::string&)> isEvent(const std::string& event) {
  return [event](const std::string& line) {
    const json j = json::parse(line, nullptr, false);
    return !j.is_discarded() && j.value("event", "") == event;
  };
}

/// Waits for the next `event` line of `p` and parses it; fails the test on timeout.
json expectEvent(ChildProcess& p, const std::string& event, std::chrono::milliseconds timeout) {
  const auto line = p.waitForLine(isEvent(event), timeout);
  EXPECT_TRUE(line.has_value()) << "no '" << event << "' event from pid " << p.pid() << " within "
                                << timeout.count() << " ms";
  return line ? json::parse(*line) : json();
}

/// All parsed lines of `p` with the given event.
std::vector<json> events(const ChildProcess& p, const std::string& event) {
  std::vector<json> out;
  for (const auto& line : p.lines()) {
    const json j = json::parse(line, nullptr, false);
    if (!j.is_discarded() && j.value("event", "") == event) {
      out.push_back(j);
    }
  }
  return out;
}

TEST(DdsMultiProcess, TwoProcessesExchangeATrajectory) {
  const int domain = 101;
  auto sub = probe(domain, {"--exit-after-trajectories", "1", "--timeout", "20"});
  auto pub = probe(domain, {"--publish", "5:2", "--points", "64", "--timeout", "20"});
  const json got = expectEvent(*sub, "trajectory", 15s);
  EXPECT_EQ(got.value("vehicle", 0), 5);
  EXPECT_EQ(got.value("revision", 0), 2);
  EXPECT_EQ(got.value("points", 0), 64);
  EXPECT_TRUE(got.value("matches", false));
  EXPECT_EQ(sub->waitExit(5s), 0);
}

TEST(DdsMultiProcess, LateJoinerReceivesLatestTrajectoryOfEveryKey) {
  const int domain = 102;
  auto pub = probe(domain, {"--publish", "1:1", "--publish", "2:1", "--publish", "1:2", "--publish",
                            "3:4", "--publish", "2:3", "--timeout", "30"});
  expectEvent(*pub, "ready", 10s);
  // The late joiner starts only after every revision was written, and lingers a moment so
  // any stale revision that (wrongly) arrived would be seen too.
  auto late =
      probe(domain, {"--exit-after-trajectories", "3", "--linger", "1.0", "--timeout", "20"});
  ASSERT_EQ(late->waitExit(25s), 0);
  std::set<std::pair<int, int>> got;
  for (const auto& t : events(*late, "trajectory")) {
    got.insert({t.value("vehicle", 0), t.value("revision", 0)});
    EXPECT_TRUE(t.value("matches", false));
  }
  EXPECT_EQ(got, (std::set<std::pair<int, int>>{{1, 2}, {2, 3}, {3, 4}}));
  EXPECT_EQ(events(*late, "trajectory").size(), 3u);
}

TEST(DdsMultiProcess, KilledPublisherIsReportedLost) {
  const int domain = 103;
  auto sub = probe(domain, {"--exit-after-lost", "1", "--timeout", "30"});
  auto pub = probe(domain, {"--publish", "9:1", "--liveliness-lease", "1.0", "--timeout", "30"});
  expectEvent(*sub, "trajectory", 15s);
  // Measured by the subscriber's own clock stamp on its "lost" event (the wall clock both
  // processes share): reaping the killed process and this test's reading of the subscriber's
  // output are not part of how fast the subscriber noticed.
  const double killed_wall_s =
      std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
  pub->signal(SIGKILL);
  ASSERT_TRUE(pub->waitExit(5s).has_value());
  // Liveliness lease 1.0 s: the loss must be noticed within about 1.5 s of the kill. The bound
  // waited for is generous (machine shared); the measured delay is checked and recorded.
  const json lost = expectEvent(*sub, "lost", 5s);
  ASSERT_TRUE(lost.contains("wall_s")) << lost.dump();
  const double delay_s = lost["wall_s"].get<double>() - killed_wall_s;
  EXPECT_GT(delay_s, 0.0) << "noticed before the kill: " << lost.dump();
  EXPECT_EQ(lost.value("vehicle", 0), 9);
  RecordProperty("lost_detection_s", std::to_string(delay_s));
  std::printf("lost detected %.3f s after SIGKILL\n", delay_s);
  EXPECT_LT(delay_s, 2.0) << "liveliness lease 1.0 s, participant lease 2.5 s";
}

TEST(DdsMultiProcess, OrderlyExitIsNotReportedLost) {
  const int domain = 104;
  auto sub = probe(domain, {"--timeout", "6"});
  auto pub = probe(domain, {"--publish", "4:1", "--timeout", "1.5"});
  expectEvent(*sub, "trajectory", 15s);
  EXPECT_EQ(pub->waitExit(10s), 0);
  ASSERT_EQ(sub->waitExit(15s), 0);
  EXPECT_TRUE(events(*sub, "lost").empty());
}

TEST(DdsMultiProcess, UdpOnlyProfileExchangesData) {
  const int domain = 105;
  const std::vector<std::string> udp = {"--transport", "udp", "--profiles", kProfiles + "udp.xml"};
  auto sub_args = udp;
  sub_args.insert(sub_args.end(), {"--exit-after-trajectories", "1", "--timeout", "20"});
  auto pub_args = udp;
  pub_args.insert(pub_args.end(), {"--publish", "6:1", "--points", "500", "--timeout", "20"});
  auto sub = probe(domain, sub_args);
  auto pub = probe(domain, pub_args);
  const json got = expectEvent(*sub, "trajectory", 15s);
  EXPECT_EQ(got.value("vehicle", 0), 6);
  EXPECT_TRUE(got.value("matches", false));
  EXPECT_EQ(sub->waitExit(5s), 0);
}

TEST(DdsMultiProcess, InitialPeersUnicastDiscovery) {
  const int domain = 106;
  const std::vector<std::string> peers = {"--transport",   "udp",    "--discovery",
                                          "initial_peers", "--peer", "127.0.0.1"};
  auto sub_args = peers;
  sub_args.insert(sub_args.end(), {"--exit-after-trajectories", "1", "--timeout", "20"});
  auto pub_args = peers;
  pub_args.insert(pub_args.end(), {"--publish", "8:1", "--timeout", "20"});
  auto sub = probe(domain, sub_args);
  auto pub = probe(domain, pub_args);
  const json got = expectEvent(*sub, "trajectory", 15s);
  EXPECT_EQ(got.value("vehicle", 0), 8);
  EXPECT_EQ(sub->waitExit(5s), 0);
}

TEST(DdsMultiProcess, DiscoveryServerMode) {
  const int domain = 107;
  const std::string port = "11911";
  // Own process group: `fastdds discovery` is a Python wrapper around fast-discovery-server,
  // and both must end with the test.
  ChildOptions server_options = probeOptions();
  server_options.own_process_group = true;
  ChildProcess server({"/usr/bin/fastdds", "discovery", "-i", "0", "-l", "127.0.0.1", "-p", port},
                      server_options);
  const std::vector<std::string> ds = {"--transport",      "udp",      "--discovery",
                                       "discovery_server", "--server", "127.0.0.1:" + port};
  auto sub_args = ds;
  sub_args.insert(sub_args.end(), {"--exit-after-trajectories", "1", "--timeout", "25"});
  auto pub_args = ds;
  pub_args.insert(pub_args.end(), {"--publish", "11:3", "--timeout", "25"});
  auto sub = probe(domain, sub_args);
  auto pub = probe(domain, pub_args);
  const json got = expectEvent(*sub, "trajectory", 20s);
  EXPECT_EQ(got.value("vehicle", 0), 11);
  EXPECT_EQ(got.value("revision", 0), 3);
  EXPECT_EQ(sub->waitExit(5s), 0);
  server.signal(SIGTERM);
  EXPECT_TRUE(server.waitExit(5s).has_value());
}

TEST(DdsMultiProcess, PublishToReceiveLatency) {
  // A figure, not a threshold: both probes run on this host and share its wall clock. The
  // series starts 2 s after the publisher, once discovery has (normally) completed; revisions
  // published before the match are simply not counted.
  const int domain = 108;
  auto sub = probe(domain, {"--exit-after-trajectories", "30", "--timeout", "30"});
  auto pub = probe(domain, {"--series", "13:40", "--series-start-s", "2.0", "--series-interval-ms",
                            "25", "--points", "200", "--timeout", "30"});
  ASSERT_TRUE(pub->waitForLine(
      [](const std::string& line) {
        const json j = json::parse(line, nullptr, false);
        return !j.is_discarded() && j.value("event", "") == "published" &&
               j.value("revision", 0) == 40;
      },
      20s));
  ASSERT_EQ(sub->waitExit(10s), 0);
  std::map<int, double> sent;
  for (const auto& p : events(*pub, "published")) {
    sent[p.value("revision", 0)] = p.value("wall_s", 0.0);
  }
  std::vector<double> latency_ms;
  for (const auto& t : events(*sub, "trajectory")) {
    const auto it = sent.find(t.value("revision", -1));
    if (t.value("vehicle", 0) == 13 && it != sent.end()) {
      latency_ms.push_back(1e3 * (t.value("wall_s", 0.0) - it->second));
    }
  }
  ASSERT_FALSE(latency_ms.empty());
  std::sort(latency_ms.begin(), latency_ms.end());
  const double median = latency_ms[latency_ms.size() / 2];
  RecordProperty("latency_median_ms", std::to_string(median));
  std::printf("publish->poll latency over %zu samples: median %.3f ms, max %.3f ms\n",
              latency_ms.size(), median, latency_ms.back());
}

}  // namespace
}  // namespace swarm::dds
