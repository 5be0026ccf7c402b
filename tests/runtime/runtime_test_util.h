#pragma once
/// Helpers of the real-process runtime tests: output directories, files, waiting for children,
/// and the shared-memory clean-up every such test binary owes the machine.

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "swarm/monitor/run_report.h"
#include "swarm/process/child_process.h"

namespace swarm::test {

/// Removes Fast DDS shared-memory segments left behind once all tests of the binary are done.
class ShmCleanEnvironment : public ::testing::Environment {
 public:
  void TearDown() override {
    if (std::system("fastdds shm clean >/dev/null 2>&1") != 0) {
      std::fprintf(stderr, "fastdds shm clean failed\n");
    }
  }
};
inline const auto* const kShmClean = ::testing::AddGlobalTestEnvironment(new ShmCleanEnvironment);

/// An empty directory `<temp>/<prefix>_<name>` for one test's outputs.
inline std::string freshDir(const std::string& prefix, const std::string& name) {
  const std::string dir = ::testing::TempDir() + "/" + prefix + "_" + name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

/// The whole file, or an empty string when it cannot be read.
inline std::string readFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The JSON lines of a file (a tool's event lines, the monitor's recording); others skipped.
inline std::vector<nlohmann::json> jsonLines(const std::string& path) {
  std::vector<nlohmann::json> out;
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);) {
    auto j = nlohmann::json::parse(line, nullptr, false);
    if (!j.is_discarded()) out.push_back(std::move(j));
  }
  return out;
}

/// True once the file at `path` contains `text`, polling for at most timeout_s.
inline bool waitForLog(const std::string& path, const std::string& text, double timeout_s) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < deadline) {
    if (readFile(path).find(text) != std::string::npos) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

/// Waits for a child to exit within timeout_s; terminates it otherwise. Returns its status.
inline int waitFor(process::ChildProcess& p, double timeout_s) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < deadline) {
    if (auto s = p.poll()) return *s;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  ADD_FAILURE() << "process " << p.pid() << " did not finish within " << timeout_s << " s";
  return p.terminate(2.0);
}

}  // namespace swarm::test
