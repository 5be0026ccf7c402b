/// DDS Security (issue 6) with real processes over real Fast DDS: certificates made by
/// scripts/make_certs at test time, the swarm started by swarm_launch, intruders by
/// swarm_intruder. Domains 60-65, 76 and 77 belong to these tests.

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include <unistd.h>

#include "../runtime/runtime_test_util.h"
#include "support/synthetic.h"
#include "swarm/dds/fast_dds_transport.h"
#include "swarm/dds/security.h"
#include "swarm/process/child_process.h"

namespace {

using swarm::process::ChildProcess;
using swarm::test::jsonLines;
using swarm::test::readFile;
using swarm::test::waitFor;
using swarm::test::waitForLog;

const std::string kBin = SWARM_BIN_DIR;
const std::string kSource = SWARM_SOURCE_DIR;
const std::string kCorridor5 = kSource + "/configs/scenarios/corridor5.yaml";

/// Seconds the intruders keep trying: longer than the swarm's discovery, handshakes and
/// negotiation window, so a forged trajectory that could match would.
constexpr double kIntruderSeconds = 30.0;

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

  /// `args` with forged states as well as trajectories.
  static std::vector<std::string> withStates(std::vector<std::string> args) {
    args.push_back("--with-states");
    return args;
  }

  /// swarm_intruder arguments for vehicle 3's identity of the swarm's CA: trajectories claiming
  /// vehicle `claim` from partition `partition` for `seconds`, moving into vehicle 2's
  /// partition after `move_after_s` seconds unless it is empty. It joins afresh when no reader
  /// matched it within 5 s, as an attacker would retry (Fast DDS 2.9 now and then never
  /// completes a participant's handshakes, docs/security.md).
  static std::vector<std::string> asVehicle3(const std::string& partition, const std::string& claim,
                                             const std::string& seconds,
                                             const std::string& move_after_s = "") {
    std::vector<std::string> args = {"--security-dir",   swarm() + "/vehicle_3",
                                     "--partition",      partition,
                                     "--claim-vehicle",  claim,
                                     "--duration-s",     seconds,
                                     "--rejoin-after-s", "5"};
    if (!move_after_s.empty()) {
      args.insert(args.end(), {"--move-to-partition", "vehicle_2", "--move-after-s", move_after_s});
    }
    return args;
  }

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
/// the trajectory topic in every partition for the whole flight, receives nothing.
TEST_F(Security, SecuredCorridor5SwarmCompletes) {
  const std::string dir = freshDir("corridor5_secured");
  const int domain = 60;
  auto p = launch(dir, domain);
  auto eavesdropper =
      intruder(dir, "eavesdropper", domain,
               {"--listen", "--partition", "*", "--duration-s", std::to_string(kIntruderSeconds)});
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
  auto listener = intruder(dir, "listener", 61,
                           {"--listen", "--security-dir", swarm() + "/monitor", "--partition", "*",
                            "--duration-s", "15"});
  auto writer = intruder(dir, "writer", 61,
                         {"--security-dir", swarm() + "/vehicle_9", "--partition", "vehicle_9",
                          "--claim-vehicle", "9", "--duration-s", "12"});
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
  // In the partition its own (foreign) permissions grant, so it does create its writer.
  auto foreign_ca = intruder(dir, "foreign", domain,
                             {"--security-dir", foreign() + "/vehicle_3", "--partition",
                              "vehicle_3", "--duration-s", seconds});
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
                          {"--security-dir", readonly() + "/vehicle_3", "--partition", "vehicle_3",
                           "--duration-s", "1"});
  EXPECT_EQ(waitFor(*refused, 30), 4) << readFile(dir + "/readonly_writer.err");
  EXPECT_EQ(lastEvent(dir + "/readonly_writer.out", "participant")["created"], true);
  EXPECT_EQ(lastEvent(dir + "/readonly_writer.out", "writer")["created"], false);

  auto allowed = intruder(dir, "allowed_writer", domain,
                          {"--security-dir", readonly() + "/vehicle_1", "--partition", "vehicle_1",
                           "--duration-s", "1"});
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

/// The partition a secured transport publishes in comes from its certificate's CN: a file that
/// is not a certificate is bad input naming the file, and only a writer in exactly the
/// vehicle's own partition may speak for it.
TEST_F(Security, PartitionComesFromTheCertificate) {
  EXPECT_EQ(swarm::dds::identityName(swarm() + "/vehicle_3"), "vehicle_3");
  EXPECT_EQ(swarm::dds::identityName(swarm() + "/monitor"), "monitor");
  const std::string broken = freshDir("bad_certificate") + "/vehicle_2";
  std::filesystem::copy(swarm() + "/vehicle_2", broken);
  std::ofstream(broken + "/cert.pem", std::ios::trunc) << "not a certificate\n";
  try {
    swarm::dds::identityName(broken);
    FAIL() << "a broken certificate must be refused";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("cert.pem is not a PEM certificate"), std::string::npos)
        << e.what();
  }
  using swarm::dds::identityMayClaim;
  const swarm::VehicleId two(2);
  EXPECT_TRUE(identityMayClaim({"vehicle_2"}, two));
  EXPECT_FALSE(identityMayClaim({"vehicle_3"}, two));
  EXPECT_FALSE(identityMayClaim({}, two)) << "the default partition speaks for nobody";
  EXPECT_FALSE(identityMayClaim({"vehicle_*"}, two)) << "a pattern is not the partition";
  EXPECT_FALSE(identityMayClaim({"vehicle_2", "vehicle_3"}, two));
}

/// A writer is refused from the moment its partitions differ from those it was first discovered
/// with, however Fast DDS reports it: a QoS change, a second discovery (this participant
/// rejoined, or the match was still pending), a change reported before any discovery; a
/// removal forgets nothing.
TEST(WriterPartitionsTest, AMovedWriterStaysRefused) {
  using swarm::dds::WriterPartitions;
  using Event = WriterPartitions::Event;
  const swarm::VehicleId two(2);
  const swarm::VehicleId three(3);
  const std::string moved = "vehicle_3, moved to vehicle_2 after discovery";
  WriterPartitions p;
  EXPECT_EQ(p.refusal("w", two), "(never discovered)");
  p.report("w", Event::kDiscovered, {"vehicle_3"});
  EXPECT_EQ(p.refusal("w", three), std::nullopt);
  EXPECT_EQ(p.refusal("w", two), "vehicle_3");
  p.report("w", Event::kDiscovered, {"vehicle_3"});
  EXPECT_EQ(p.refusal("w", three), std::nullopt) << "rediscovered unchanged";

  for (const Event how : {Event::kChanged, Event::kDiscovered}) {
    WriterPartitions q;
    q.report("w", Event::kDiscovered, {"vehicle_3"});
    q.report("w", how, {"vehicle_2"});
    EXPECT_EQ(q.refusal("w", two), moved);
    EXPECT_EQ(q.refusal("w", three), moved);
    q.report("w", Event::kRemoved, {});
    q.report("w", Event::kDiscovered, {"vehicle_3"});
    EXPECT_EQ(q.refusal("w", three), moved) << "moving back, or a removal, clears nothing";
  }
  WriterPartitions r;
  r.report("w", Event::kDiscovered, {"vehicle_3"});
  r.report("w", Event::kRemoved, {"vehicle_3"});
  r.report("w", Event::kDiscovered, {"vehicle_2"});
  EXPECT_EQ(r.refusal("w", two), moved) << "rediscovered elsewhere after its removal";
  WriterPartitions s;
  s.report("w", Event::kChanged, {"vehicle_2"});
  EXPECT_NE(s.refusal("w", two), std::nullopt) << "a change reported before any discovery";
}

/// Every "key N" counter of a vehicle's closing line ("vehicle 2 arrived: ..., duplicate_writer
/// 0, partition_mismatch 12"), by key; empty if the line is missing.
std::map<std::string, long> closingCounters(const std::string& out) {
  std::map<std::string, long> counters;
  const std::string text = "\n" + out;  // the closing line may be the first one
  const std::size_t at = text.rfind("\nvehicle ");
  if (at == std::string::npos) return counters;
  std::istringstream line(text.substr(at + 1, text.find('\n', at + 1) - at - 1));
  for (std::string item; std::getline(line, item, ',');) {
    std::istringstream words(item);
    std::string key;
    long value = -1;
    if (words >> key >> value) counters[key] = value;
  }
  return counters;
}

/// Vehicle 3's identity may publish only in partition vehicle_3: a writer in vehicle 2's
/// partition, in the default partition or in the pattern vehicle_* is refused by access control
/// when it is created. From its own partition it reaches a secured vehicle's transport, which
/// accepts its trajectories and states as vehicle 3's and refuses those claiming vehicle 2, also
/// after the writer moved into vehicle 2's partition (Fast DDS does not unmatch a writer whose
/// changed partition fails the remote check), and after the reader rejoined the domain and
/// discovered the moved writer afresh.
TEST_F(Security, IdentityPublishesOnlyAsItsOwnVehicle) {
  const std::string dir = freshDir("own_partition");
  const int domain = 76;
  const std::vector<std::string> refused_partitions = {"vehicle_2", "", "vehicle_*"};
  for (std::size_t i = 0; i < refused_partitions.size(); ++i) {
    const std::string& partition = refused_partitions[i];
    const std::string out = dir + "/refused" + std::to_string(i) + ".out";
    const std::string err = dir + "/refused" + std::to_string(i) + ".err";
    auto refused =
        intruder(dir, "refused" + std::to_string(i), domain, asVehicle3(partition, "2", "1"));
    EXPECT_EQ(waitFor(*refused, 30), 4) << partition << ": " << readFile(err);
    EXPECT_EQ(lastEvent(out, "participant")["created"], true) << partition << ": " << readFile(out);
    EXPECT_EQ(lastEvent(out, "writer")["created"], false) << partition << ": " << readFile(out);
    // Fast DDS's refusal is logged on stderr: stdout carries only the intruder's JSON lines,
    // which its log thread would otherwise interleave mid-line.
    EXPECT_NE(readFile(err).find("Error checking creation of local writer"), std::string::npos)
        << partition << ": " << readFile(err);
    EXPECT_EQ(readFile(out).find("SECURITY"), std::string::npos) << readFile(out);
  }

  swarm::dds::DdsOptions o;
  o.domain_id = domain;
  o.security_dir = swarm() + "/vehicle_1";
  auto reader = swarm::dds::makeFastDdsTransport(o);
  const std::string seconds = "10";
  auto itself = intruder(dir, "itself", domain, withStates(asVehicle3("vehicle_3", "3", seconds)));
  auto spoof = intruder(dir, "spoof", domain, withStates(asVehicle3("vehicle_3", "2", seconds)));
  auto mover =
      intruder(dir, "mover", domain, withStates(asVehicle3("vehicle_3", "2", seconds, "3")));
  std::map<std::uint32_t, int> delivered;
  std::map<std::uint32_t, int> delivered_states;
  std::map<std::string, int> mismatches_by_kind;
  int mismatches = 0;
  int moved_mismatches = 0;
  // The reader rejoins the domain once the mover's moved samples arrive: its new participant finds
  // the mover's writer already in vehicle 2's partition, and must not take it for vehicle 2's.
  bool rejoined = false;
  int duplicate_writers = 0;
  const std::vector<std::pair<std::string, ChildProcess*>> writers = {
      {"itself", itself.get()}, {"spoof", spoof.get()}, {"mover", mover.get()}};
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  for (const auto& [name, p] : writers) {
    while (!p->poll() && std::chrono::steady_clock::now() < deadline) {
      const swarm::agent::Inbox in = reader->poll();
      for (const auto& t : in.trajectories) ++delivered[t.vehicle.value()];
      for (const auto& st : in.states) ++delivered_states[st.vehicle.value()];
      duplicate_writers += static_cast<int>(in.duplicate_writers.size());
      for (const auto& m : in.partition_mismatches) {
        EXPECT_EQ(m.vehicle.value(), 2u);
        ++mismatches_by_kind[m.kind];
        ++mismatches;
        moved_mismatches += m.sender_partition == "vehicle_3, moved to vehicle_2 after discovery";
      }
      if (!rejoined && moved_mismatches > 0) {
        ASSERT_TRUE(reader->rejoin());
        rejoined = true;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }
  for (const auto& [name, p] : writers) {
    EXPECT_EQ(waitFor(*p, 10), 0) << name << ": " << readFile(dir + "/" + name + ".err");
    EXPECT_GE(lastEvent(dir + "/" + name + ".out", "done").value("max_matched", 0), 1)
        << name << " must really have reached the reader";
  }
  EXPECT_EQ(lastEvent(dir + "/mover.out", "moved")["ok"], true);
  EXPECT_GT(delivered[3], 0) << "vehicle 3's identity speaks as vehicle 3";
  EXPECT_EQ(delivered.count(2), 0u) << "vehicle 3's identity never speaks as vehicle 2";
  EXPECT_GT(delivered_states[3], 0) << "its states as vehicle 3 are delivered";
  EXPECT_EQ(delivered_states.count(2), 0u) << "and none claiming vehicle 2";
  EXPECT_GT(mismatches_by_kind["trajectory"], 0);
  EXPECT_GT(mismatches_by_kind["state"], 0);
  EXPECT_EQ(mismatches_by_kind.size(), 2u);
  EXPECT_GT(mismatches, 0);
  EXPECT_GT(moved_mismatches, 0) << "the mover's samples after its move are refused too";
  EXPECT_TRUE(rejoined);
  EXPECT_EQ(duplicate_writers, 0) << "the moved writer is never taken for vehicle 2's";
}

/// During a secured corridor5 run, vehicle 3's valid identity tries to publish as vehicle 2 in
/// three ways: from vehicle 2's partition (refused at creation), from its own partition, and
/// from its own partition moving into vehicle 2's, forging trajectories and states. The swarm
/// completes; no vehicle and not the monitor accept anything from it: every vehicle counts
/// partition mismatches, nothing else is dropped, vehicle 2's recorded trajectories are only its
/// own and no forged state is recorded.
TEST_F(Security, VehicleIdentityCannotSpeakForAnotherDuringSecuredCorridor5) {
  const std::string dir = freshDir("corridor5_identity");
  const int domain = 77;
  auto swarm_run = launch(dir, domain);
  // The attempts start once the monitor hears every vehicle (the vehicles are negotiating or
  // just launched): the swarm's own handshakes are done, so the intruders' (Fast DDS 2.9 now
  // and then never completes a handshake when many run at once, "Measured cost" in
  // docs/security.md) cannot cost the swarm or the monitor a peer.
  ASSERT_TRUE(waitForLog(dir + "/launch.out", "| v5 ", 60)) << readFile(dir + "/launch.out");
  const std::string seconds = std::to_string(kIntruderSeconds);
  auto refused = intruder(dir, "refused", domain, asVehicle3("vehicle_2", "2", seconds));
  auto spoof = intruder(dir, "spoof", domain, withStates(asVehicle3("vehicle_3", "2", seconds)));
  auto mover =
      intruder(dir, "mover", domain, withStates(asVehicle3("vehicle_3", "2", seconds, "3")));
  EXPECT_EQ(waitFor(*refused, 60), 4) << readFile(dir + "/refused.err");
  EXPECT_EQ(lastEvent(dir + "/refused.out", "writer")["created"], false);
  // Readers (five vehicles and the monitor) the better-connected spoofing writer matched at
  // once: a reader whose handshake with both intruders never completed cannot have heard them
  // (Fast DDS 2.9 now and then never completes any handshake of a participant; the moved case
  // alone is also IdentityPublishesOnlyAsItsOwnVehicle's).
  int reached = 0;
  for (const auto& [name, process] : {std::pair{"spoof", spoof.get()}, {"mover", mover.get()}}) {
    EXPECT_EQ(waitFor(*process, kIntruderSeconds + 60), 0)
        << readFile(dir + "/" + std::string(name) + ".err");
    const nlohmann::json done = lastEvent(dir + "/" + std::string(name) + ".out", "done");
    ASSERT_FALSE(done.is_null()) << name << " did not finish";
    EXPECT_GT(done["written"].get<int>(), 0) << name;
    EXPECT_GT(done["states_written"].get<int>(), 0) << name;
    reached = std::max(reached, done["max_matched"].get<int>());
  }
  EXPECT_GE(reached, 1) << "the spoofs must really have reached readers";
  if (lastEvent(dir + "/mover.out", "done").value("max_matched", 0) > 0) {
    EXPECT_EQ(lastEvent(dir + "/mover.out", "moved")["ok"], true);
  }
  ASSERT_EQ(waitFor(*swarm_run, 300), 0) << readFile(dir + "/launch.err");

  const swarm::monitor::RunReport r = swarm::monitor::loadRunReport(dir + "/report.json");
  expectAllArrivedSafely(r);
  EXPECT_GT(r.partition_mismatch_messages, 0u);
  EXPECT_EQ(r.duplicate_writer_messages, 0u);
  EXPECT_EQ(r.unknown_vehicle_messages, 0u);
  int vehicle2_trajectories = 0;
  for (const auto& j : jsonLines(dir + "/recording.jsonl")) {
    if (j.value("type", "") == "state") {
      EXPECT_LT(j.value("revision", 0u), 1000000u) << "a forged state was recorded: " << j.dump();
    }
    if (j.value("type", "") != "trajectory") continue;
    EXPECT_LT(j.value("revision", 0u), 1000000u)
        << "a forged trajectory was recorded: " << j.dump();
    vehicle2_trajectories += j.value("vehicle", 0u) == 2u;
  }
  EXPECT_GT(vehicle2_trajectories, 0) << "vehicle 2's own trajectories are recorded";
  int counting = 0;
  for (int id = 1; id <= 5; ++id) {
    const std::string out = readFile(dir + "/vehicle_" + std::to_string(id) + ".out");
    const std::map<std::string, long> c = closingCounters(out);
    ASSERT_EQ(c.count("partition_mismatch"), 1u) << "vehicle " << id << ": " << out;
    counting += c.at("partition_mismatch") > 0;
    for (const char* zero : {"duplicate_writer", "unknown_vehicle", "rejected"}) {
      EXPECT_EQ(c.count(zero) ? c.at(zero) : -1, 0) << zero << ", vehicle " << id << ": " << out;
    }
  }
  // Every vehicle the spoofs reached counted them (all five when they matched six readers).
  EXPECT_GE(counting, reached - 1) << "readers reached: " << reached;
  EXPECT_GT(counting, 0);
}

}  // namespace
