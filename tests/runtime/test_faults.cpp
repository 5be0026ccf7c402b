/// Issue 6 faults injected into real vehicle processes over Fast DDS: a vehicle killed mid-flight
/// and restarted, and a vehicle whose clock is off.

#include <gtest/gtest.h>
#include <signal.h>
#include <time.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <thread>

#include "runtime_test_util.h"
#include "swarm/process/child_process.h"

namespace {

using swarm::monitor::RunReport;
using swarm::process::ChildProcess;
using swarm::test::readFile;
using swarm::test::waitFor;
using swarm::test::waitForLog;

std::string freshDir(const std::string& name) {
  return swarm::test::freshDir("swarm_faults", name);
}

const std::string kBin = SWARM_BIN_DIR;
const std::string kCorridor = std::string(SWARM_SOURCE_DIR) + "/configs/scenarios/corridor5.yaml";

/// The vehicle killed and restarted.
constexpr int kVictim = 1;

/// The issue's bound on noticing a killed vehicle: the 1 s liveliness lease plus delivery.
constexpr double kDetectBoundS = 1.5;

/// Seconds since local midnight now, the time base of the log lines ("HH:MM:SS.mmm").
double secondsOfDayNow() {
  const auto now = std::chrono::system_clock::now();
  const std::time_t t = std::chrono::system_clock::to_time_t(now);
  std::tm tm{};
  localtime_r(&t, &tm);
  const double frac =
      std::chrono::duration<double>(now.time_since_epoch()).count() - static_cast<double>(t);
  return tm.tm_hour * 3600.0 + tm.tm_min * 60.0 + tm.tm_sec + frac;
}

/// Time of day of the first log line containing `text`, or nullopt.
std::optional<double> logTime(const std::string& path, const std::string& text) {
  std::istringstream in(readFile(path));
  const std::regex stamp(R"(^(\d\d):(\d\d):(\d\d\.\d+) )");
  for (std::string line; std::getline(in, line);) {
    std::smatch m;
    if (line.find(text) != std::string::npos && std::regex_search(line, m, stamp)) {
      return std::stod(m[1]) * 3600.0 + std::stod(m[2]) * 60.0 + std::stod(m[3]);
    }
  }
  return std::nullopt;
}

/// A swarm started process by process, so a test can kill and restart one by its PID.
struct Swarm {
  std::string dir;
  int domain;
  std::unique_ptr<ChildProcess> monitor;
  std::map<int, std::unique_ptr<ChildProcess>> agents;

  Swarm(std::string d, int dom) : dir(std::move(d)), domain(dom) {
    monitor = std::make_unique<ChildProcess>(
        std::vector<std::string>{kBin + "/swarm_monitor", "--config", kCorridor, "--out", dir,
                                 "--domain", std::to_string(domain), "--timeout", "200"},
        swarm::process::ChildOptions{dir + "/monitor.out", dir + "/monitor.log"});
  }
  void start(int id, std::vector<std::string> extra = {}, const std::string& suffix = "") {
    std::vector<std::string> argv{kBin + "/swarm_agent",
                                  "--config",
                                  kCorridor,
                                  "--id",
                                  std::to_string(id),
                                  "--domain",
                                  std::to_string(domain),
                                  "--body-file",
                                  bodyFile(id),
                                  "--log-level",
                                  "debug"};
    argv.insert(argv.end(), extra.begin(), extra.end());
    const std::string base = dir + "/vehicle_" + std::to_string(id) + suffix;
    agents[id] = std::make_unique<ChildProcess>(
        argv, swarm::process::ChildOptions{base + ".out", base + ".log"});
  }
  std::string bodyFile(int id) const { return dir + "/body_" + std::to_string(id); }
  std::string log(int id) const { return dir + "/vehicle_" + std::to_string(id) + ".log"; }
  RunReport finish() {
    for (auto& [id, a] : agents) EXPECT_EQ(waitFor(*a, 200), 0) << "vehicle " << id;
    EXPECT_EQ(waitFor(*monitor, 60), 0);
    return swarm::monitor::loadRunReport(dir + "/report.json");
  }
};

void expectSafe(const RunReport& r) {
  EXPECT_EQ(r.arrived, 5);
  EXPECT_EQ(r.collisions, 0);
  EXPECT_EQ(r.separation_violations, 0);
  EXPECT_GE(r.min_separation_m.value(), r.required_separation_m);
  EXPECT_GE(r.min_obstacle_clearance_m.value(), r.safety_distance_m);
}

TEST(Faults, KilledVehicleIsAvoidedAndRejoinsFromItsBody) {
  const std::string dir = freshDir("crash");
  Swarm s(dir, 46);
  for (int id = 1; id <= 5; ++id) s.start(id);
  // Vehicle 1 flies last through the tunnel (it ranks last), so nobody follows it closer than
  // its peers can react: the 1 s detection is 5 s simulated at time scale 5, 5 m at v_max.
  ASSERT_TRUE(waitForLog(s.log(kVictim), "launching", 60)) << readFile(s.log(kVictim));
  // Mid-flight, with no warning: once its body is 4 m from its start (it may hover there first).
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (std::chrono::steady_clock::now() < deadline) {
    std::string word;
    int who = 0;
    double x = 0, y = 0, z = 0;
    std::istringstream(readFile(s.bodyFile(kVictim))) >> word >> who >> x >> y >> z;
    if (word == "vehicle" && std::hypot(x - 2.0, y - 5.0, z - 3.0) > 4.0) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_EQ(::kill(s.agents[kVictim]->pid(), SIGKILL), 0);
  const double killed_at = secondsOfDayNow();
  EXPECT_EQ(waitFor(*s.agents[kVictim], 5), 128 + SIGKILL);
  const std::string body_before = readFile(s.bodyFile(kVictim));
  std::filesystem::rename(s.log(kVictim),
                          dir + "/vehicle_" + std::to_string(kVictim) + "_killed.log");
  // Every other vehicle notices within the bound and keeps clear of where it stopped.
  int noticed = 0;
  for (int id = 2; id <= 5; ++id) {
    if (readFile(s.log(id)).find("arrived") != std::string::npos) continue;  // already home
    ASSERT_TRUE(waitForLog(s.log(id), "vehicle " + std::to_string(kVictim) + " lost liveliness", 5))
        << "vehicle " << id;
    const std::optional<double> at =
        logTime(s.log(id), "vehicle " + std::to_string(kVictim) + " lost liveliness");
    ASSERT_TRUE(at);
    EXPECT_LE(*at - killed_at, kDetectBoundS) << "vehicle " << id;
    std::printf("vehicle %d noticed the kill after %.3f s\n", id, *at - killed_at);
    ++noticed;
  }
  EXPECT_GE(noticed, 1);
  // Restarted, it resumes from its simulated body, not from the scenario start.
  std::this_thread::sleep_for(std::chrono::seconds(2));
  double bx = 0, by = 0, bz = 0;
  std::string word;
  int who = 0;
  std::istringstream(body_before) >> word >> who >> bx >> by >> bz;
  ASSERT_EQ(word, "vehicle") << body_before;
  EXPECT_GT(std::hypot(bx - 2.0, by - 5.0, bz - 3.0), 1.0) << "the body had left its start";
  s.start(kVictim);
  const RunReport r = s.finish();
  expectSafe(r);
  const std::string log_victim = readFile(s.log(kVictim));
  std::smatch m;
  ASSERT_TRUE(std::regex_search(
      log_victim, m,
      std::regex(R"(resuming from the body's position \(([-\d.e]+), ([-\d.e]+), ([-\d.e]+)\))")))
      << log_victim;
  // The restart starts where the killed process left its body (logged to 6 digits).
  EXPECT_NEAR(std::stod(m[1]), bx, 1e-3);
  EXPECT_NEAR(std::stod(m[2]), by, 1e-3);
  EXPECT_NEAR(std::stod(m[3]), bz, 1e-3);
  for (int id = 2; id <= 5; ++id) {
    EXPECT_NE(
        readFile(s.log(id)).find("trajectory of vehicle " + std::to_string(kVictim) + " revision"),
        std::string::npos);
  }
  EXPECT_FALSE(std::filesystem::exists(s.bodyFile(kVictim))) << "removed once it landed";
  EXPECT_FALSE(r.per_vehicle.at(swarm::VehicleId(kVictim)).lost);
}

TEST(Faults, VehicleWithClockOffsetIsDetectedAndTheSwarmStaysSafe) {
  const std::string dir = freshDir("clock");
  Swarm s(dir, 48);
  for (int id = 1; id <= 5; ++id) {
    s.start(id, id == 4 ? std::vector<std::string>{"--clock-offset-s", "2.0"}
                        : std::vector<std::string>{});
  }
  const RunReport r = s.finish();
  expectSafe(r);
  EXPECT_EQ(r.clock_offset_suspects, std::vector<swarm::VehicleId>{swarm::VehicleId(4)});
  EXPECT_NEAR(r.per_vehicle.at(swarm::VehicleId(4)).clock_offset_s.value(), -2.0, 0.1);
  for (int id : {1, 2, 3, 5}) {
    EXPECT_NE(readFile(s.log(id)).find("CLOCK OFFSET: vehicle 4"), std::string::npos)
        << "vehicle " << id;
  }
  EXPECT_NE(readFile(s.log(4)).find("CLOCK OFFSET: vehicle 1"), std::string::npos);
}

}  // namespace
