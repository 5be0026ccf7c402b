/// docker-compose.yml is valid for docker-compose and describes a swarm that really completes:
/// each service's command runs here as a native process (no Docker engine on these machines).

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "swarm/monitor/run_report.h"
#include "swarm/process/child_process.h"

namespace {

using swarm::process::ChildProcess;

const std::string kSource = SWARM_SOURCE_DIR;
const std::string kBin = SWARM_BIN_DIR;
/// Where the image installs the project (Dockerfile WORKDIR).
const std::string kImageRoot = "/opt/swarm/";

std::string capture(const std::string& cmd, int* exit_code) {
  std::string out;
  FILE* p = popen((cmd + " 2>&1").c_str(), "r");
  if (!p) return out;
  char buf[4096];
  while (std::fgets(buf, sizeof(buf), p)) out += buf;
  const int status = pclose(p);
  *exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return out;
}

TEST(Compose, FileValidatesWithDockerCompose) {
  int code = -1;
  const std::string out =
      capture("docker-compose -f " + kSource + "/docker-compose.yml config -q", &code);
  EXPECT_EQ(code, 0) << out;
}

TEST(Compose, EveryServiceCommandRunsAsANativeSwarm) {
  int code = -1;
  const std::string normalized =
      capture("docker-compose -f " + kSource + "/docker-compose.yml config", &code);
  ASSERT_EQ(code, 0) << normalized;
  const YAML::Node services = YAML::Load(normalized)["services"];
  ASSERT_TRUE(services && services.IsMap());
  const std::string out = ::testing::TempDir() + "/swarm_compose";
  std::filesystem::remove_all(out);
  std::filesystem::create_directories(out);
  std::vector<std::unique_ptr<ChildProcess>> vehicles;
  std::unique_ptr<ChildProcess> monitor;
  int vehicle_services = 0;
  // The monitor first, as depends_on asks; then every vehicle.
  for (const bool want_monitor : {true, false}) {
    for (const auto& kv : services) {
      const std::string name = kv.first.as<std::string>();
      if ((name == "monitor") != want_monitor) continue;
      std::vector<std::string> argv;
      for (const auto& a : kv.second["command"]) {
        std::string arg = a.as<std::string>();
        if (arg.rfind("swarm_", 0) == 0 && argv.empty()) arg = kBin + "/" + arg;
        if (arg == kImageRoot + "out/compose") arg = out;
        if (arg.rfind(kImageRoot, 0) == 0) arg = kSource + "/" + arg.substr(kImageRoot.size());
        argv.push_back(arg);
      }
      argv.insert(argv.end(), {"--domain", "47"});  // keep this test apart from others
      auto p = std::make_unique<ChildProcess>(
          argv, swarm::process::ChildOptions{out + "/" + name + ".out", out + "/" + name + ".log"});
      if (want_monitor) {
        monitor = std::move(p);
      } else {
        ++vehicle_services;
        vehicles.push_back(std::move(p));
      }
    }
  }
  ASSERT_TRUE(monitor);
  EXPECT_EQ(vehicle_services, 5);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(240);
  while (!monitor->poll() && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  ASSERT_TRUE(monitor->poll()) << "the compose swarm did not finish";
  EXPECT_EQ(*monitor->poll(), 0);
  for (auto& v : vehicles) {
    while (!v->poll() && std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    EXPECT_EQ(v->poll().value_or(-1), 0);
  }
  const swarm::monitor::RunReport r = swarm::monitor::loadRunReport(out + "/report.json");
  EXPECT_EQ(r.arrived, 5);
  EXPECT_EQ(r.collisions, 0);
  EXPECT_EQ(r.separation_violations, 0);
  EXPECT_TRUE(r.roadmap_digests_equal);
}

}  // namespace
