/// Real local swarms (swarm_launch: one process per vehicle over Fast DDS, and the monitor) in
/// real maps (issue 16): the FR-079 corridor scan (OctoMap) and a crop of MovingAI's DA1. Each
/// must arrive 6/6 without collision, and the flown paths are checked against the map itself
/// (the octree's leaves, unknown space as occupied; the voxel map's voxels), not against the
/// obstacle points the vehicles plan with.

#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <array>
#include <cmath>
#include <fstream>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "runtime_test_util.h"
#include "swarm/config/scenario.h"
#include "swarm/env/safety.h"
#include "swarm/process/child_process.h"

namespace {

using swarm::Vec3;
using swarm::process::ChildProcess;
using swarm::test::readFile;

const std::string kBin = SWARM_BIN_DIR;
const std::string kSource = SWARM_SOURCE_DIR;

int launch(const std::string& scenario, const std::string& dir, int domain, double timeout_s) {
  ChildProcess p({kBin + "/swarm_launch", kSource + "/configs/scenarios/" + scenario, "--out", dir,
                  "--domain", std::to_string(domain), "--plain"},
                 swarm::process::ChildOptions{dir + "/launch.out", dir + "/launch.err"});
  return swarm::test::waitFor(p, timeout_s);
}

/// Every flown point: the states of the recording, joined per vehicle by straight segments
/// walked in steps of at most step_m.
std::vector<Vec3> flownPoints(const std::string& recording, double step_m) {
  std::map<int, Vec3> last;
  std::vector<Vec3> out;
  std::ifstream in(recording);
  for (std::string line; std::getline(in, line);) {
    const auto j = nlohmann::json::parse(line, nullptr, false);
    if (j.is_discarded() || j.value("type", "") != "state") continue;
    const auto& p = j["position"];
    const Vec3 here(p[0].get<double>(), p[1].get<double>(), p[2].get<double>());
    const int v = j["vehicle"].get<int>();
    if (last.count(v)) {
      const Vec3 from = last[v];
      const int n = std::max(1, static_cast<int>(std::ceil((here - from).norm() / step_m)));
      for (int k = 1; k <= n; ++k) out.push_back(from + (here - from) * (double(k) / n));
    } else {
      out.push_back(here);
    }
    last[v] = here;
  }
  return out;
}

/// Smallest distance from the points to a blocked cell of side cell_m (cells on the lattice
/// k·cell_m), looking up to radius_m around each point; radius_m when none is closer.
double minClearance(const std::vector<Vec3>& points, double cell_m, double radius_m,
                    const std::function<bool(const Vec3&)>& blocked_at_centre) {
  double best = radius_m;
  const int n = static_cast<int>(std::ceil(radius_m / cell_m)) + 1;
  for (const Vec3& p : points) {
    const Vec3 base = (p / cell_m).array().floor().matrix();
    for (int i = -n; i <= n; ++i) {
      for (int j = -n; j <= n; ++j) {
        for (int k = -n; k <= n; ++k) {
          const Vec3 c = (base + Vec3(i + 0.5, j + 0.5, k + 0.5)) * cell_m;
          const Vec3 gap = ((p - c).cwiseAbs() - Vec3::Constant(cell_m / 2)).cwiseMax(0.0);
          const double d = gap.norm();
          if (d < best && blocked_at_centre(c)) best = d;
        }
      }
    }
  }
  return best;
}

void expectArrivedSafely(const std::string& dir, int vehicles) {
  const swarm::monitor::RunReport r = swarm::monitor::loadRunReport(dir + "/report.json");
  EXPECT_EQ(r.arrived, vehicles);
  EXPECT_EQ(r.collisions, 0);
  EXPECT_EQ(r.separation_violations, 0);
  EXPECT_TRUE(r.roadmap_digests_equal);
  ASSERT_TRUE(r.min_obstacle_clearance_m.has_value());
  EXPECT_GE(*r.min_obstacle_clearance_m, r.safety_distance_m);
}

TEST(MapsRuntime, Fr079CorridorSixVehiclesArriveClearOfTheScan) {
  const std::string dir = swarm::test::freshDir("maps_runtime", "fr079");
  ASSERT_EQ(launch("fr079_corridor6.yaml", dir, 72, 200), 0) << readFile(dir + "/launch.err");
  expectArrivedSafely(dir, 6);
  const swarm::config::Scenario s =
      swarm::config::loadScenario(kSource + "/configs/scenarios/fr079_corridor6.yaml");
  const double d_safe = swarm::env::safetyDistance(s.limits);
  octomap::OcTree tree(0.1);
  ASSERT_TRUE(tree.readBinary(kSource + "/configs/maps/geb079.bt"));
  const std::vector<Vec3> flown = flownPoints(dir + "/recording.jsonl", 0.04);
  ASSERT_GT(flown.size(), 100u);
  // Unknown space (no leaf) counts as occupied, as the scenario says.
  const double clearance =
      minClearance(flown, tree.getResolution(), d_safe + 0.2, [&](const Vec3& c) {
        const octomap::OcTreeNode* n = tree.search(c.x(), c.y(), c.z());
        return n == nullptr || tree.isNodeOccupied(n);
      });
  EXPECT_GE(clearance, d_safe) << "closest approach to an occupied or unknown leaf";
  std::printf("fr079: %zu flown points, min clearance to the octree %.3f m (d_safe %.3f m)\n",
              flown.size(), clearance, d_safe);
}

TEST(MapsRuntime, Da1CropSixVehiclesArriveClearOfTheVoxels) {
  const std::string dir = swarm::test::freshDir("maps_runtime", "da1");
  ASSERT_EQ(launch("da1_crop6.yaml", dir, 73, 200), 0) << readFile(dir + "/launch.err");
  expectArrivedSafely(dir, 6);
  const swarm::config::Scenario s =
      swarm::config::loadScenario(kSource + "/configs/scenarios/da1_crop6.yaml");
  const double d_safe = swarm::env::safetyDistance(s.limits);
  // The scenario's placement: voxel (x, y, z) spans world [x, x+1] - (150, 78, 236), cropped
  // to world [0, 36] x [0, 36] x [0, 16] (outside the crop the map holds nothing).
  std::ifstream in(kSource + "/configs/maps/DA1.3dmap");
  std::string word;
  int nx = 0, ny = 0, nz = 0;
  in >> word >> nx >> ny >> nz;
  std::set<std::array<int, 3>> voxels;
  for (int x, y, z; in >> x >> y >> z;) voxels.insert({x - 150, y - 78, z - 236});
  const std::vector<Vec3> flown = flownPoints(dir + "/recording.jsonl", 0.04);
  ASSERT_GT(flown.size(), 100u);
  const double clearance = minClearance(flown, 1.0, d_safe + 0.2, [&](const Vec3& c) {
    if (c.x() < 0 || c.y() < 0 || c.z() < 0 || c.x() > 36 || c.y() > 36 || c.z() > 16) {
      return false;
    }
    return voxels.count({static_cast<int>(std::floor(c.x())), static_cast<int>(std::floor(c.y())),
                         static_cast<int>(std::floor(c.z()))}) > 0;
  });
  EXPECT_GE(clearance, d_safe) << "closest approach to a blocked voxel";
  std::printf("da1: %zu flown points, min clearance to the voxels %.3f m (d_safe %.3f m)\n",
              flown.size(), clearance, d_safe);
}

}  // namespace
