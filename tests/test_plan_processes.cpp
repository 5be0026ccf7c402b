/// Runs the real swarm_agent binary in separate processes (the --plan-only contract).

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <sstream>

namespace {

const std::string kAgent = std::string(SWARM_BIN_DIR) + "/swarm_agent";
const std::string kCorridor = std::string(SWARM_SOURCE_DIR) + "/configs/scenarios/corridor5.yaml";

struct ProcessResult {
  int exit_code = -1;
  std::string out;
};

ProcessResult run(const std::string& args) {
  ProcessResult r;
  FILE* p = popen((kAgent + " " + args + " 2>&1").c_str(), "r");
  if (!p) return r;
  char buf[4096];
  while (std::fgets(buf, sizeof(buf), p)) r.out += buf;
  const int status = pclose(p);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

nlohmann::json plan(const std::string& config, int id) {
  const ProcessResult r =
      run("--config " + config + " --id " + std::to_string(id) + " --plan-only");
  EXPECT_EQ(r.exit_code, 0) << r.out;
  return nlohmann::json::parse(r.out);
}

TEST(PlanProcesses, TwoProcessesBuildTheSameRoadmap) {
  const nlohmann::json a = plan(kCorridor, 1);
  const nlohmann::json b = plan(kCorridor, 2);
  EXPECT_EQ(a["roadmap_digest"], b["roadmap_digest"]);
  EXPECT_EQ(a["roadmap_nodes"], 4000);
  EXPECT_EQ(a["roadmap_edges"], b["roadmap_edges"]);
  for (const char* key :
       {"vehicle_id", "status", "roadmap_digest", "roadmap_nodes", "roadmap_edges", "waypoints",
        "control_points", "knots", "duration_s", "plan_time_ms"}) {
    EXPECT_TRUE(a.contains(key)) << key;
  }
  EXPECT_EQ(a["knots"].size(), a["control_points"].size() + 4);
}

TEST(PlanProcesses, DifferentSeedGivesDifferentDigest) {
  std::ifstream in(kCorridor);
  std::stringstream text;
  text << in.rdbuf();
  const std::string changed = std::regex_replace(text.str(), std::regex("seed: 42"), "seed: 43");
  ASSERT_NE(changed, text.str());
  const std::string path = ::testing::TempDir() + "/corridor5_seed43.yaml";
  std::ofstream(path) << changed;
  EXPECT_NE(plan(kCorridor, 1)["roadmap_digest"], plan(path, 1)["roadmap_digest"]);
}

TEST(PlanProcesses, FiveVehiclesAllPlanAndConverge) {
  std::vector<std::set<int>> nodes;
  for (int id = 1; id <= 5; ++id) {
    const nlohmann::json p = plan(kCorridor, id);
    EXPECT_EQ(p["status"], "ok");
    EXPECT_GT(p["duration_s"].get<double>(), 0.0);
    nodes.push_back(p["roadmap_path_nodes"].get<std::set<int>>());
  }
  // Converging paths: every vehicle's roadmap path shares nodes with at least two others.
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    int sharing = 0;
    for (std::size_t j = 0; j < nodes.size(); ++j) {
      if (i == j) continue;
      int common = 0;
      for (int n : nodes[i]) common += nodes[j].count(n);
      sharing += common > 0;
    }
    EXPECT_GE(sharing, 2) << "vehicle " << i + 1;
  }
}

TEST(PlanProcesses, BadInputGivesClearErrorAndNonZeroExit) {
  const ProcessResult unknown_id = run("--config " + kCorridor + " --id 99 --plan-only");
  EXPECT_NE(unknown_id.exit_code, 0);
  EXPECT_NE(unknown_id.out.find("no vehicle with id 99"), std::string::npos) << unknown_id.out;
  const std::string path = ::testing::TempDir() + "/broken.yaml";
  std::ofstream(path) << "name: x\nbounds: {min: [0,0,0], max: [1,1,1]}\n";
  const ProcessResult broken = run("--config " + path + " --id 1 --plan-only");
  EXPECT_NE(broken.exit_code, 0);
  EXPECT_NE(broken.out.find(path + ": vehicle_limits: missing"), std::string::npos) << broken.out;
}

/// --transport takes the scenario's names, udp and builtin; the old name "default" is refused.
TEST(PlanProcesses, TransportFlagTakesTheScenariosNames) {
  for (const char* transport : {"udp", "builtin"}) {
    const ProcessResult r =
        run("--config " + kCorridor + " --id 1 --plan-only --transport " + transport);
    EXPECT_EQ(r.exit_code, 0) << transport << ": " << r.out;
  }
  const ProcessResult old =
      run("--config " + kCorridor + " --id 1 --plan-only --transport default");
  EXPECT_NE(old.exit_code, 0);
  EXPECT_NE(old.out.find("--transport: default is not udp or builtin"), std::string::npos)
      << old.out;
}

}  // namespace
