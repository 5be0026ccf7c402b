/// DDS Security (issue 6) with real processes over real Fast DDS: certificates made by
/// scripts/make_certs at test time, the swarm started by swarm_launch, intruders by
/// swarm_intruder. Domains 60-64 belong to these tests.

#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include <unistd.h>

#include "../runtime/runtime_test_util.h"
#include "support/synthetic.h"
#include "swarm/dds/fast_dds_transport.h"
#include "swarm/process/child_process.h"

namespace {

using swarm::process::ChildProcess;
using swarm::test::readFile;
using swarm::test::waitFor;

const std::string kBin = SWARM_BIN_DIR;
const std::string kSource = SWARM_SOURCE_DIR;
const std::string kCorridor5 = kSource + "/configs/scenarios/corridor5.yaml";

/// Seconds the intruders keep trying: longer than the swarm's discovery, handshakes and
/// negotiation window, so a forged trajectory that could match would.
constexpr double kIntruderSeconds = 30.0;

/// The JSON lines of a file (swarm_intruder's stdout, the monitor's recording).
std::vector<nlohmann::json> jsonLines(const std::string& path) {
  std::vector<nlohmann::json> out;
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);) {
    auto j = nlohmann::json::parse(line, nullptr, false);
    if (!j.is_discarded()) out.push_back(std::move(j));
  }
  return out;
}

/// The last line of an intruder's output whose "event" is `event` (null if none).
nlohmann::json lastEvent(const std::string& path, const std::string& event) {
  nlohmann::json found;
  for (const auto& j : jsonLines(path)) {
    if (j.value("event", "") == event) found = j;
  }
  return found;
}

/// Runs argv to completion (stdout and stderr into dir/name.out and .err); returns its status.
int run(const std::vector<std::string>& argv, const std::string& dir, const std::string& name,
        double timeout_s) {
  ChildProcess p(
      argv, swarm::process::ChildOptions{dir + "/" + name + ".out", dir + "/" + name + ".err"});
  return waitFor(p, timeout_s);
}

/// Starts swarm_intruder with `args` on `domain`; output in dir/name.out.
std::unique_ptr<ChildProcess> intruder(const std::string& dir, const std::string& name, int domain,
                                       std::vector<std::string> args) {
  std::vector<std::string> argv = {kBin + "/swarm_intruder", "--domain", std::to_string(domain)};
  argv.insert(argv.end(), args.begin(), args.end());
  return std::make_unique<ChildProcess>(
      argv, swarm::process::ChildOptions{dir + "/" + name + ".out", dir + "/" + name + ".err"});
}

/// Certificates shared by every test: the swarm's, a foreign CA's and a read-only variant.
class Security : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // ctest runs each test in its own process, possibly in parallel: one root per process.
    root_ = ::testing::TempDir() + "/swarm_security_" + std::to_string(::getpid());
    std::filesystem::remove_all(root_);
    std::filesystem::create_directories(root_);
    const std::string script = kSource + "/scripts/make_certs";
    // vehicle_9 is a legitimate identity outside the scenario, for the positive control.
    ASSERT_EQ(run({"/bin/bash", script, swarm(), "--vehicles", "1,2,3,4,5,9", "--monitor"}, root_,
                  "make_certs_swarm", 60),
              0)
        << readFile(root_ + "/make_certs_swarm.err");
    ASSERT_EQ(run({"/bin/bash", script, foreign(), "--vehicles", "3", "--ca-name", "foreign_ca"},
                  root_, "make_certs_foreign", 60),
              0)
        << readFile(root_ + "/make_certs_foreign.err");
    ASSERT_EQ(run({"/bin/bash", script, readonly(), "--vehicles", "1,3", "--readonly-vehicle", "3"},
                  root_, "make_certs_readonly", 60),
              0)
        << readFile(root_ + "/make_certs_readonly.err");
  }

  /// Removes the certificates (outputs are kept only when a test failed) and the
  /// shared-memory segments the finished participants left behind.
  static void TearDownTestSuite() {
    std::filesystem::remove_all(swarm());
    std::filesystem::remove_all(foreign());
    std::filesystem::remove_all(readonly());
    if (!::testing::UnitTest::GetInstance()->Failed()) std::filesystem::remove_all(root_);
    std::system("fastdds shm clean >/dev/null 2>&1");
  }

  static std::string swarm() { return root_ + "/certs_swarm"; }
  static std::string foreign() { return root_ + "/certs_foreign"; }
  static std::string readonly() { return root_ + "/certs_readonly"; }

  static std::string freshDir(const std::string& name) {
    const std::string dir = root_ + "/" + name;
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    return dir;
  }

  static std::unique_ptr<ChildProcess> launch(const std::string& dir, int domain) {
    return std::make_unique<ChildProcess>(
        std::vector<std::string>{kBin + "/swarm_launch", kCorridor5, "--out", dir, "--domain",
                                 std::to_string(domain), "--plain", "--security-dir", swarm()},
        swarm::process::ChildOptions{dir + "/launch.out", dir + "/launch.err"});
  }

  static inline std::string root_;
};

void expectAllArrivedSafely(const swarm::monitor::RunReport& r) {
  EXPECT_EQ(r.vehicles, 5u);
  EXPECT_EQ(r.arrived, 5);
  EXPECT_EQ(r.collisions, 0);
  EXPECT_EQ(r.separation_violations, 0);
  EXPECT_TRUE(r.roadmap_digests_equal);
  EXPECT_EQ(r.rejected_messages, 0u);
  EXPECT_EQ(r.undecodable_messages, 0u);
}

/// The secured swarm completes while an unsecured eavesdropper on its domain, subscribed to
/// the trajectory topic for the whole flight, receives nothing.
TEST_F(Security, SecuredCorridor5SwarmCompletes) {
  const std::string dir = freshDir("corridor5_secured");
  const int domain = 60;
  auto p = launch(dir, domain);
  auto eavesdropper = intruder(dir, "eavesdropper", domain,
                               {"--listen", "--duration-s", std::to_string(kIntruderSeconds)});
  ASSERT_EQ(waitFor(*p, 300), 0) << readFile(dir + "/launch.err");
  EXPECT_EQ(waitFor(*eavesdropper, kIntruderSeconds + 60), 0)
      << readFile(dir + "/eavesdropper.err");
  const swarm::monitor::RunReport r = swarm::monitor::loadRunReport(dir + "/report.json");
  expectAllArrivedSafely(r);
  EXPECT_GT(r.trajectory_messages, 0u);
  EXPECT_EQ(lastEvent(dir + "/eavesdropper.out", "reader")["created"], true);
  EXPECT_EQ(lastEvent(dir + "/eavesdropper.out", "done")["received"], 0);
  // Fast DDS logs security errors (a failed handshake, a refused endpoint) on stdout.
  for (int id = 1; id <= 5; ++id) {
    const std::string out = readFile(dir + "/vehicle_" + std::to_string(id) + ".out");
    EXPECT_EQ(out.find("SECURITY Error"), std::string::npos) << "vehicle " << id << ": " << out;
  }
}

/// The intruder program matches a secured reader when its identity is valid: the zero matches
/// below are the security layer's doing, not the intruder's.
TEST_F(Security, ValidIdentityMatchesAndDelivers) {
  const std::string dir = freshDir("control");
  auto listener =
      intruder(dir, "listener", 61,
               {"--listen", "--security-dir", swarm() + "/monitor", "--duration-s", "15"});
  auto writer = intruder(
      dir, "writer", 61,
      {"--security-dir", swarm() + "/vehicle_9", "--claim-vehicle", "9", "--duration-s", "12"});
  EXPECT_EQ(waitFor(*writer, 60), 0) << readFile(dir + "/writer.err");
  EXPECT_EQ(waitFor(*listener, 60), 0) << readFile(dir + "/listener.err");
  EXPECT_GE(lastEvent(dir + "/writer.out", "done").value("max_matched", 0), 1);
  EXPECT_GT(lastEvent(dir + "/listener.out", "done").value("received", 0), 0);
}

/// A participant with no certificate, or with a certificate of another CA, publishes forged
/// trajectories of vehicle 3 during the secured swarm's whole negotiation and flight: neither
/// ever matches a reader, and the swarm's report and recording show no trace of them.
TEST_F(Security, IntrudersCannotInjectTrajectories) {
  const std::string dir = freshDir("intruders");
  const int domain = 62;
  auto swarm_run = launch(dir, domain);
  const std::string seconds = std::to_string(kIntruderSeconds);
  auto unsecured = intruder(dir, "unsecured", domain, {"--duration-s", seconds});
  auto foreign_ca = intruder(dir, "foreign", domain,
                             {"--security-dir", foreign() + "/vehicle_3", "--duration-s", seconds});
  const std::vector<std::pair<std::string, ChildProcess*>> intruders = {
      {"unsecured", unsecured.get()}, {"foreign", foreign_ca.get()}};
  for (const auto& [name, process] : intruders) {
    EXPECT_EQ(waitFor(*process, kIntruderSeconds + 60), 0) << readFile(dir + "/" + name + ".err");
  }
  ASSERT_EQ(waitFor(*swarm_run, 300), 0) << readFile(dir + "/launch.err");

  for (const char* name : {"unsecured", "foreign"}) {
    const nlohmann::json done = lastEvent(dir + "/" + std::string(name) + ".out", "done");
    ASSERT_FALSE(done.is_null()) << name << " did not finish";
    EXPECT_GT(done["written"].get<int>(), 0) << name << " must really have tried";
    EXPECT_EQ(done["max_matched"], 0) << name << " matched a reader of the secured swarm";
  }

  const swarm::monitor::RunReport r = swarm::monitor::loadRunReport(dir + "/report.json");
  expectAllArrivedSafely(r);
  for (const auto& j : jsonLines(dir + "/recording.jsonl")) {
    EXPECT_FALSE(j.value("type", "") == "trajectory" && j.value("revision", 0u) >= 1000000u)
        << "a forged trajectory reached the monitor: " << j.dump();
    EXPECT_NE(j.value("what", ""), "rejected_trajectory") << j.dump();
  }
}

/// A secured transport that rejoins (the remedy for a handshake Fast DDS 2.9 never completed)
/// authenticates afresh: the peer receives what it publishes afterwards, and it receives the
/// peer's latest trajectory again.
TEST_F(Security, SecuredRejoinAuthenticatesAfreshBothWays) {
  using swarm::dds::testing::syntheticTrajectory;
  swarm::dds::DdsOptions o;
  o.domain_id = 65;
  o.security_dir = swarm() + "/vehicle_1";
  auto a = swarm::dds::makeFastDdsTransport(o);
  o.security_dir = swarm() + "/vehicle_2";
  auto b = swarm::dds::makeFastDdsTransport(o);
  // Polls `t` for up to 20 s until a trajectory of `vehicle` with `revision` arrives.
  const auto receives = [](swarm::agent::Transport& t, std::uint32_t vehicle,
                           std::uint32_t revision) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (std::chrono::steady_clock::now() < deadline) {
      for (const auto& tr : t.poll().trajectories) {
        if (tr.vehicle.value() == vehicle && tr.revision == revision) return true;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return false;
  };
  a->publishTrajectory(syntheticTrajectory(1, 1));
  b->publishTrajectory(syntheticTrajectory(2, 1));
  ASSERT_TRUE(receives(*b, 1, 1));
  ASSERT_TRUE(receives(*a, 2, 1));
  ASSERT_TRUE(a->rejoin());
  a->publishTrajectory(syntheticTrajectory(1, 2));
  EXPECT_TRUE(receives(*b, 1, 2)) << "the peer hears the rejoined participant";
  EXPECT_TRUE(receives(*a, 2, 1)) << "the rejoined participant hears the peer's latest again";
}

/// Vehicle 3's permissions allow publishing states and obstacles but not trajectories: Fast DDS
/// refuses to create its trajectory writer (check_create_datawriter fails locally), so the
/// agent stops at start-up naming the writer, and a bare writer with the same identity is
/// refused too, while vehicle 1 of the same CA and permissions CA may create one.
TEST_F(Security, ReadOnlyVehicleCannotPublishTrajectories) {
  const std::string dir = freshDir("readonly");
  const int domain = 63;
  const int agent = run({kBin + "/swarm_agent", "--config", kCorridor5, "--id", "3", "--domain",
                         std::to_string(domain), "--security-dir", readonly() + "/vehicle_3"},
                        dir, "vehicle_3", 60);
  EXPECT_EQ(agent, 4) << readFile(dir + "/vehicle_3.err");
  EXPECT_NE(readFile(dir + "/vehicle_3.err").find("creating the writer of swarm/trajectory"),
            std::string::npos)
      << readFile(dir + "/vehicle_3.err");

  auto refused = intruder(dir, "readonly_writer", domain,
                          {"--security-dir", readonly() + "/vehicle_3", "--duration-s", "1"});
  EXPECT_EQ(waitFor(*refused, 30), 4) << readFile(dir + "/readonly_writer.err");
  EXPECT_EQ(lastEvent(dir + "/readonly_writer.out", "participant")["created"], true);
  EXPECT_EQ(lastEvent(dir + "/readonly_writer.out", "writer")["created"], false);

  auto allowed = intruder(dir, "allowed_writer", domain,
                          {"--security-dir", readonly() + "/vehicle_1", "--duration-s", "1"});
  EXPECT_EQ(waitFor(*allowed, 30), 0) << readFile(dir + "/allowed_writer.err");
  EXPECT_EQ(lastEvent(dir + "/allowed_writer.out", "writer")["created"], true);
}

/// A security directory lacking a file is bad input: the agent exits 3 naming the file; the
/// launcher's option check refuses a root without the monitor's directory (CLI11's exit code
/// for a failed validation, 105, like every other option check of the tools).
TEST_F(Security, IncompleteSecurityDirIsBadInput) {
  const std::string dir = freshDir("incomplete");
  const std::string broken = dir + "/vehicle_2";
  std::filesystem::copy(swarm() + "/vehicle_2", broken);
  std::filesystem::remove(broken + "/permissions.p7s");
  EXPECT_EQ(run({kBin + "/swarm_agent", "--config", kCorridor5, "--id", "2", "--domain", "64",
                 "--security-dir", broken},
                dir, "agent", 30),
            3);
  EXPECT_NE(readFile(dir + "/agent.err").find("missing permissions.p7s"), std::string::npos)
      << readFile(dir + "/agent.err");
  EXPECT_EQ(run({kBin + "/swarm_launch", kCorridor5, "--out", dir + "/launch", "--domain", "64",
                 "--security-dir", dir},
                dir, "launch", 30),
            105)
      << readFile(dir + "/launch.err");
  EXPECT_NE(readFile(dir + "/launch.err").find("has no monitor/ directory"), std::string::npos)
      << readFile(dir + "/launch.err");
}

}  // namespace
