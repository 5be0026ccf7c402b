/// Real local swarms (swarm_launch: one process per vehicle over Fast DDS, and the monitor) in
/// real maps (issue 16): the FR-079 corridor scan (OctoMap) and a crop of MovingAI's DA1. Each
/// must arrive 6/6 without collision, and the flown paths are checked against the map itself
/// (the octree's leaves, unknown space as occupied; the voxel map's voxels), not against the
/// obstacle points the vehicles plan with. The visual report and the Foxglove export of each run
/// must draw the map. Bad map files make every tool that reads scenarios exit 3 naming the file.

#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <array>
#include <cmath>
#include <fstream>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <utility>
#include <vector>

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
const std::string kNode = SWARM_NODE;
/// Fewest voxels a drawing of either map may have: both maps hold walls of thousands of cells.
constexpr std::size_t kMinDrawnVoxels = 2000;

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

/// True when the cube of half-side half_m around p overlaps a blocked cell of side cell_m
/// (cells on the lattice k·cell_m).
bool overlapsBlocked(const Vec3& p, double half_m, double cell_m,
                     const std::function<bool(const Vec3&)>& blocked_at_centre) {
  const Vec3 lo = ((p - Vec3::Constant(half_m)) / cell_m).array().floor().matrix();
  const Vec3 hi = ((p + Vec3::Constant(half_m)) / cell_m).array().ceil().matrix();
  for (double i = lo.x(); i < hi.x(); ++i) {
    for (double j = lo.y(); j < hi.y(); ++j) {
      for (double k = lo.z(); k < hi.z(); ++k) {
        if (blocked_at_centre(Vec3(i + 0.5, j + 0.5, k + 0.5) * cell_m)) return true;
      }
    }
  }
  return false;
}

/// A map drawing: the voxel size and the centres of the voxels drawn.
struct Drawing {
  double voxel_m = 0.0;
  std::vector<Vec3> points;
};

Drawing drawingFrom(const nlohmann::json& voxel_m, const nlohmann::json& points) {
  Drawing d;
  d.voxel_m = voxel_m.get<double>();
  for (const auto& p : points)
    d.points.emplace_back(p[0].get<double>(), p[1].get<double>(), p[2].get<double>());
  return d;
}

/// The point cloud the visual report draws: `point_cloud` of the JSON data embedded in the page.
Drawing reportDrawing(const std::string& html_path) {
  const std::string html = readFile(html_path);
  const std::string open = "<script id=\"report-data\" type=\"application/json\">";
  const std::size_t from = html.find(open);
  const std::size_t to = html.find("</script>", from);
  if (from == std::string::npos || to == std::string::npos) {
    ADD_FAILURE() << html_path << " holds no report data";
    return {};
  }
  const auto data = nlohmann::json::parse(html.substr(from + open.size(), to - from - open.size()));
  return drawingFrom(data["point_cloud"]["voxel_m"], data["point_cloud"]["points"]);
}

/// The point cloud of the run's Foxglove export: swarm_report --mcap as a process, the file read
/// back by tests/report/check_mcap.mjs (@mcap/core's indexed reader, every message checked
/// against its official schema), which dumps the /scene/point_cloud points.
Drawing mcapDrawing(const std::string& dir) {
  ChildProcess report({kBin + "/swarm_report", dir + "/recording.jsonl", "--mcap",
                       dir + "/run.mcap", "--log-level", "warn"},
                      swarm::process::ChildOptions{dir + "/mcap.out", dir + "/mcap.err"});
  EXPECT_EQ(swarm::test::waitFor(report, 120), 0) << readFile(dir + "/mcap.err");
  ChildProcess check(
      {kNode, kSource + "/tests/report/check_mcap.mjs", dir + "/run.mcap", dir + "/recording.jsonl",
       "--dump-cloud", dir + "/mcap_cloud.json"},
      swarm::process::ChildOptions{dir + "/check_mcap.out", dir + "/check_mcap.err"});
  EXPECT_EQ(swarm::test::waitFor(check, 120), 0) << readFile(dir + "/check_mcap.err");
  const auto dumped = nlohmann::json::parse(readFile(dir + "/mcap_cloud.json"), nullptr, false);
  if (dumped.is_discarded()) {
    ADD_FAILURE() << "no point cloud dumped from " << dir << "/run.mcap";
    return {};
  }
  EXPECT_EQ(dumped["frame_id"], "world");
  return drawingFrom(dumped["voxel_m"], dumped["points"]);
}

/// Where a map drawing must lie and what it must show.
struct MapExpectation {
  Vec3 lo_m, hi_m;  ///< the region the scenario reads map content from
  /// The extent of the map's blocked space in that region, which the drawing must span.
  Vec3 content_lo_m, content_hi_m;
  double cell_m = 0.0;  ///< the map's cells lie on the lattice k·cell_m
  std::function<bool(const Vec3&)> blocked_at_centre;
};

/// The drawing shows the map: at least min_points voxels, each centred within half a voxel of the
/// region and overlapping blocked space of the map itself, together spanning at least 90 % of
/// the map's blocked extent along x and y.
void expectDrawsTheMap(const Drawing& d, const std::string& what, std::size_t min_points,
                       const MapExpectation& m) {
  EXPECT_GE(d.points.size(), min_points) << what;
  ASSERT_GT(d.voxel_m, 0.0) << what;
  const Vec3 grow = Vec3::Constant(d.voxel_m / 2 + 1e-6);
  Vec3 seen_lo = Vec3::Constant(1e300), seen_hi = Vec3::Constant(-1e300);
  std::size_t outside = 0, off_map = 0;
  for (const Vec3& p : d.points) {
    seen_lo = seen_lo.cwiseMin(p);
    seen_hi = seen_hi.cwiseMax(p);
    outside +=
        ((p - m.lo_m + grow).array() < 0.0).any() || ((m.hi_m + grow - p).array() < 0.0).any();
    off_map += !overlapsBlocked(p, d.voxel_m / 2, m.cell_m, m.blocked_at_centre);
  }
  EXPECT_EQ(outside, 0u) << what << ": drawn voxels outside " << m.lo_m.transpose() << " .. "
                         << m.hi_m.transpose();
  EXPECT_EQ(off_map, 0u) << what << ": drawn voxels with no blocked map space in them";
  for (int a = 0; a < 2; ++a) {
    EXPECT_GE(seen_hi[a] - seen_lo[a], 0.9 * (m.content_hi_m[a] - m.content_lo_m[a]))
        << what << ": axis " << a;
  }
  std::printf("%s: %zu voxels of %.2f m, spanning [%.2f, %.2f, %.2f] .. [%.2f, %.2f, %.2f]\n",
              what.c_str(), d.points.size(), d.voxel_m, seen_lo.x(), seen_lo.y(), seen_lo.z(),
              seen_hi.x(), seen_hi.y(), seen_hi.z());
}

/// The visual report (report.html, rendered by swarm_launch) and the Foxglove export of the run
/// both draw the map, the same voxels.
void expectReportAndExportDrawTheMap(const std::string& dir, std::size_t min_points,
                                     const MapExpectation& m) {
  const Drawing page = reportDrawing(dir + "/report.html");
  expectDrawsTheMap(page, "report.html", min_points, m);
  const Drawing mcap = mcapDrawing(dir);
  expectDrawsTheMap(mcap, "run.mcap", min_points, m);
  EXPECT_EQ(mcap.points.size(), page.points.size());
  EXPECT_DOUBLE_EQ(mcap.voxel_m, page.voxel_m);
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
  // The drawn map: blocked space (occupied or unknown leaves) of the planning bounds grown by
  // the scenario's map reach (d_safe + spacing·√2/2); unknown space fills the region's corners.
  const Vec3 pad = Vec3::Constant(d_safe + s.obstacle_point_spacing_m * std::sqrt(2.0) / 2.0);
  const Vec3 lo = s.bounds.min_m - pad, hi = s.bounds.max_m + pad;
  expectReportAndExportDrawTheMap(
      dir, kMinDrawnVoxels, {lo, hi, lo, hi, tree.getResolution(), [&](const Vec3& c) {
                               const octomap::OcTreeNode* n = tree.search(c.x(), c.y(), c.z());
                               return n == nullptr || tree.isNodeOccupied(n);
                             }});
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
  // The drawn map: the crop's voxels within the planning bounds grown by the map reach.
  const Vec3 pad = Vec3::Constant(d_safe + s.obstacle_point_spacing_m * std::sqrt(2.0) / 2.0);
  const Vec3 lo = (s.bounds.min_m - pad).cwiseMax(Vec3::Zero());
  const Vec3 hi = (s.bounds.max_m + pad).cwiseMin(Vec3(36, 36, 16));
  Vec3 content_lo = Vec3::Constant(1e300), content_hi = Vec3::Constant(-1e300);
  for (const auto& [x, y, z] : voxels) {
    const Vec3 v_lo(x, y, z), v_hi = v_lo + Vec3::Ones();
    if ((v_hi.array() <= lo.array()).any() || (v_lo.array() >= hi.array()).any()) continue;
    content_lo = content_lo.cwiseMin(v_lo.cwiseMax(lo));
    content_hi = content_hi.cwiseMax(v_hi.cwiseMin(hi));
  }
  expectReportAndExportDrawTheMap(dir, kMinDrawnVoxels,
                                  {lo, hi, content_lo, content_hi, 1.0, [&](const Vec3& c) {
                                     return voxels.count({static_cast<int>(std::floor(c.x())),
                                                          static_cast<int>(std::floor(c.y())),
                                                          static_cast<int>(std::floor(c.z()))}) > 0;
                                   }});
  std::printf("da1: the crop's voxels span [%.1f, %.1f, %.1f] .. [%.1f, %.1f, %.1f]\n",
              content_lo.x(), content_lo.y(), content_lo.z(), content_hi.x(), content_hi.y(),
              content_hi.z());
}

/// Writes scenario `name` into dir with `obstacle` (a YAML flow mapping naming a map file in dir,
/// relative to the scenario) as its only obstacle; returns the scenario's path.
std::string writeBadMapScenario(const std::string& dir, const std::string& name,
                                const std::string& obstacle) {
  const std::string path = dir + "/" + name + ".yaml";
  std::ofstream(path) << "name: " << name << "\nbounds: {min: [0, 0, 0], max: [4, 4, 3]}\n"
                      << "obstacles:\n  - " << obstacle << "\nobstacle_point_spacing_m: 0.25\n"
                      << "vehicle_limits: {size_m: 0.2, v_max_mps: 0.5, a_max_mps2: 1.0, "
                         "reaction_time_s: 0.1}\n"
                      << "roadmap: {seed: 1, samples: 50, k_neighbours: 8, max_edge_length_m: 2}\n"
                      << "separation_m: 0.5\nvehicles:\n"
                      << "  - {id: 1, start: [1, 1, 1], goal: [3, 3, 1]}\n";
  return path;
}

/// The first `n` bytes of a file.
std::string head(const std::string& path, std::size_t n) { return readFile(path).substr(0, n); }

/// A binary little-endian PLY header announcing `vertices` float vertices.
std::string plyHeader(int vertices) {
  return "ply\nformat binary_little_endian 1.0\nelement vertex " + std::to_string(vertices) +
         "\nproperty float x\nproperty float y\nproperty float z\nend_header\n";
}

/// A binary PCD header announcing `points` float points.
std::string pcdHeader(int points) {
  const std::string n = std::to_string(points);
  return "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH " + n +
         "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " + n + "\nDATA binary\n";
}

/// Every tool that reads a scenario (vehicle, launcher, monitor) started as a real process on a
/// scenario whose octomap, voxel_map or point_cloud (PCD, PLY) file is missing, truncated or of
/// the wrong format: each exits 3 (kExitBadInput) within 30 s and its stderr names the scenario
/// field, the map file and the problem. Each reads the scenario before it creates a DDS
/// participant; domain 75 (used by no other test) in case one did not.
TEST(MapsRuntime, BadMapFilesMakeEveryScenarioToolExitThreeNamingTheFile) {
  const std::string dir = swarm::test::freshDir("maps_runtime", "bad_maps");
  const std::string bt = kSource + "/configs/maps/geb079.bt";
  const std::string voxels = kSource + "/configs/maps/DA1.3dmap";
  const std::string twelve_floats(12 * 4, '\0');
  /// One bad map file: its name in dir, its content (none: the file is missing), the problem
  /// stderr must name, and the scenario's obstacle entry (FILE standing for the file).
  struct BadMap {
    std::string file;
    std::optional<std::string> content;
    std::string problem;
    std::string obstacle;
  };
  const std::string octomap = "octomap: {file: FILE}";
  const std::string voxel_map = "voxel_map: {file: FILE, voxel_size_m: 1, origin: [0, 0, 0]}";
  const std::string cloud = "point_cloud: {file: FILE}";
  const std::vector<BadMap> cases = {
      {"missing.bt", std::nullopt, "map file does not exist", octomap},
      {"truncated.bt", head(bt, readFile(bt).size() / 2), "truncated tree data", octomap},
      {"wrong_magic.bt", head(voxels, 4096), "not an OctoMap file", octomap},
      {"missing.3dmap", std::nullopt, "map file does not exist", voxel_map},
      // Cut in the middle of a voxel's line ("x y" without z).
      {"truncated.3dmap", head(voxels, 25), "line 2: voxel must be three integers", voxel_map},
      {"wrong_magic.3dmap", head(bt, 4096), "not a MovingAI 3D map", voxel_map},
      {"missing.pcd", std::nullopt, "map file does not exist", cloud},
      {"truncated.pcd", pcdHeader(8) + twelve_floats, "truncated point data", cloud},
      {"wrong_magic.pcd", plyHeader(4) + twelve_floats, "not a PCD file", cloud},
      {"missing.ply", std::nullopt, "map file does not exist", cloud},
      {"truncated.ply", plyHeader(8) + twelve_floats, "truncated point data", cloud},
      {"wrong_magic.ply", pcdHeader(4) + twelve_floats, "not a PLY file", cloud},
  };
  ASSERT_EQ(head(voxels, 25), "voxel 389 313 511\n142 206") << "the cut must fall inside a line";
  for (const BadMap& c : cases) {
    const std::string map_path = dir + "/" + c.file;
    if (c.content) std::ofstream(map_path, std::ios::binary) << *c.content;
    std::string obstacle = c.obstacle;
    obstacle.replace(obstacle.find("FILE"), 4, c.file);
    const std::string name =
        c.file.substr(0, c.file.find('.')) + "_" + c.file.substr(c.file.find('.') + 1);
    const std::string scenario = writeBadMapScenario(dir, name, obstacle);
    const std::string field = "obstacles[0]." + obstacle.substr(0, obstacle.find(':')) + ".file: ";
    const std::vector<std::pair<std::string, std::vector<std::string>>> tools = {
        {"swarm_agent", {"--config", scenario, "--id", "1", "--domain", "75"}},
        {"swarm_launch",
         {scenario, "--out", dir + "/" + name + "_launch", "--domain", "75", "--plain"}},
        {"swarm_monitor",
         {"--config", scenario, "--out", dir + "/" + name + "_monitor", "--domain", "75"}},
    };
    for (const auto& [tool, args] : tools) {
      std::vector<std::string> argv{kBin + "/" + tool};
      argv.insert(argv.end(), args.begin(), args.end());
      const std::string err = dir + "/" + name + "_" + tool + ".err";
      ChildProcess p(argv,
                     swarm::process::ChildOptions{dir + "/" + name + "_" + tool + ".out", err});
      EXPECT_EQ(swarm::test::waitFor(p, 30), 3)
          << tool << " on " << c.file << ": " << readFile(err);
      const std::string text = readFile(err);
      EXPECT_NE(text.find(scenario + ": " + field + map_path + ": " + c.problem), std::string::npos)
          << tool << " on " << c.file << " should name the field, the file and \"" << c.problem
          << "\"; stderr: " << text;
    }
  }
}

}  // namespace
