#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "swarm/config/scenario.h"
#include "swarm/env/clearance_map.h"
#include "swarm/maps/maps.h"
#include "swarm/roadmap/roadmap.h"

namespace swarm::maps {
namespace {

constexpr double kRes = 0.1;

/// A small tree: a 0.8 m occupied block pruned into one leaf of depth 13, single occupied leaves,
/// and a free slab; everything else unknown.
std::string smallTree(bool full = false) {
  octomap::OcTree tree(kRes);
  for (double x = 0.05; x < 0.8; x += kRes) {
    for (double y = 0.05; y < 0.8; y += kRes) {
      for (double z = 0.05; z < 0.8; z += kRes) tree.updateNode(x, y, z, true);
    }
  }
  for (double x = -1.95; x < 1.95; x += kRes) {
    for (double y = -1.95; y < 1.95; y += kRes) {
      for (double z = 1.05; z < 2.0; z += kRes) tree.updateNode(x, y, z, false);
    }
  }
  tree.updateNode(-1.05, -1.05, 1.45, true);
  tree.updateNode(1.25, 0.35, 1.55, true);
  tree.toMaxLikelihood();
  tree.prune();
  std::ostringstream out;
  if (full) {
    tree.write(out);
  } else {
    tree.writeBinary(out);
  }
  return out.str();
}

const Bounds kRegion{Vec3(-2, -2, 0), Vec3(2, 2, 2)};

TEST(Octomap, PrunedLeavesCoverTheirWholeExtent) {
  const std::string bytes = smallTree();
  octomap::OcTree check(kRes);
  std::istringstream in(bytes);
  ASSERT_TRUE(check.readBinary(in));
  int coarse = 0;
  for (auto it = check.begin_leafs(); it != check.end_leafs(); ++it) {
    coarse += check.isNodeOccupied(*it) && it.getDepth() < 16;
  }
  ASSERT_GE(coarse, 1) << "the fixture must hold a leaf above full depth";
  const CellGrid g = parseOctomap(bytes, "t.bt", kRegion, {0.5, UnknownSpace::kFree});
  for (double x = 0.01; x < 0.8; x += 0.07) {
    for (double z = 0.01; z < 0.8; z += 0.07) EXPECT_TRUE(g.blockedAt(Vec3(x, 0.4, z))) << x << z;
  }
  EXPECT_TRUE(g.blockedAt(Vec3(-1.05, -1.05, 1.45)));
  EXPECT_FALSE(g.blockedAt(Vec3(0.0, 0.0, 1.5)));
  EXPECT_FALSE(g.blockedAt(Vec3(-1.5, 1.5, 0.5))) << "unknown is free here";
  EXPECT_EQ(g.blockedCount(), 8u * 8u * 8u + 2u);
}

TEST(Octomap, UnknownSpaceIsOccupiedByDefault) {
  const CellGrid g = parseOctomap(smallTree(), "t.bt", kRegion, OctomapOptions{});
  EXPECT_TRUE(g.blockedAt(Vec3(-1.5, 1.5, 0.5)));
  EXPECT_FALSE(g.blockedAt(Vec3(0.0, 0.0, 1.5)));
}

TEST(Octomap, FullTreeFileReadsLikeTheBinaryOne) {
  const CellGrid a = parseOctomap(smallTree(false), "t.bt", kRegion, OctomapOptions{});
  const CellGrid b = parseOctomap(smallTree(true), "t.ot", kRegion, OctomapOptions{});
  EXPECT_EQ(a.blockedCount(), b.blockedCount());
  EXPECT_EQ(a.obstaclePoints(0.5), b.obstaclePoints(0.5));
}

/// The message of the MapError parseOctomap raises, or "accepted".
std::string octomapError(const std::string& bytes, const std::string& name, double threshold) {
  try {
    parseOctomap(bytes, name, kRegion, {threshold, UnknownSpace::kFree});
  } catch (const MapError& e) {
    return e.what();
  }
  return "accepted";
}

/// A .bt file stores leaves only as occupied or free, read back at OctoMap's clamping limits
/// (0.971, 0.1192): a threshold above the one frees every scanned obstacle, one at or below the
/// other fills every free leaf. Both are errors naming the field and the file; the limits
/// themselves work.
TEST(Octomap, ThresholdOutsideWhatTheLeavesHoldIsRejected) {
  const std::string bt = smallTree();
  EXPECT_EQ(octomapError(bt, "t.bt", 0.98)
                .rfind("t.bt: occupancy_threshold 0.980000 is above the "
                       "highest occupancy a leaf of this tree holds (0.97",
                       0),
            0u)
      << octomapError(bt, "t.bt", 0.98);
  EXPECT_EQ(octomapError(bt, "t.bt", 0.1)
                .rfind("t.bt: occupancy_threshold 0.100000 is at or below "
                       "the lowest occupancy a leaf of this tree holds (0.11",
                       0),
            0u)
      << octomapError(bt, "t.bt", 0.1);
  const std::size_t blocked =
      parseOctomap(bt, "t.bt", kRegion, {0.5, UnknownSpace::kFree}).blockedCount();
  EXPECT_EQ(parseOctomap(bt, "t.bt", kRegion, {0.971, UnknownSpace::kFree}).blockedCount(),
            blocked);
  EXPECT_EQ(parseOctomap(bt, "t.bt", kRegion, {0.12, UnknownSpace::kFree}).blockedCount(), blocked);
}

/// A full .ot tree stores each leaf's own log-odds: a leaf written with a higher clamping limit
/// holds more than 0.971, and a threshold it reaches is accepted and finds it occupied.
TEST(Octomap, FullTreeLeafAboveTheDefaultClampIsHonoured) {
  octomap::OcTree tree(kRes);
  tree.setClampingThresMax(0.999);
  for (int i = 0; i < 20; ++i) tree.updateNode(0.05, 0.05, 0.05, true);
  tree.updateNode(0.25, 0.05, 0.05, true);  // one hit: 0.7
  std::ostringstream out;
  tree.write(out);
  const CellGrid g = parseOctomap(out.str(), "t.ot", kRegion, {0.98, UnknownSpace::kFree});
  EXPECT_TRUE(g.blockedAt(Vec3(0.05, 0.05, 0.05)));
  EXPECT_FALSE(g.blockedAt(Vec3(0.25, 0.05, 0.05)));
  EXPECT_NE(octomapError(out.str(), "t.ot", 0.9995).find("is above the highest occupancy"),
            std::string::npos);
}

/// The clearance map over the obstacle points never reports more clearance than the cells truly
/// have (brute force over every blocked cell), and reports blocked space as closer than reach.
TEST(Octomap, ObstaclePointsAreSoundAgainstTheCells) {
  const CellGrid g = parseOctomap(smallTree(), "t.bt", kRegion, OctomapOptions{});
  const double spacing = kRes * std::sqrt(1.5);
  const double reach = 0.45;
  const env::ClearanceMap map({env::PointCloud{g.obstaclePoints(reach)}}, spacing);
  std::vector<Vec3> blocked_centres;
  for (double x = -1.95; x < 2.0; x += kRes) {
    for (double y = -1.95; y < 2.0; y += kRes) {
      for (double z = 0.05; z < 2.0; z += kRes) {
        if (g.blockedAt(Vec3(x, y, z))) blocked_centres.emplace_back(x, y, z);
      }
    }
  }
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> ux(-2, 2), uz(0, 2);
  int free_checked = 0;
  for (int n = 0; n < 3000; ++n) {
    const Vec3 p(ux(rng), ux(rng), uz(rng));
    if (g.blockedAt(p)) {
      EXPECT_LT(map.clearance(p), reach - spacing * std::sqrt(2.0) / 2.0) << p.transpose();
      continue;
    }
    double truth = 1e9;
    for (const Vec3& c : blocked_centres) {
      const Vec3 q = ((p - c).cwiseAbs() - Vec3::Constant(kRes / 2)).cwiseMax(0.0);
      truth = std::min(truth, q.norm());
    }
    EXPECT_LE(map.clearance(p), truth + 1e-9) << p.transpose();
    ++free_checked;
  }
  EXPECT_GT(free_checked, 300);
}

/// The separable 3×3×3 minimum keeps exactly the cells the definition names: every blocked
/// cell with a free cell among its 26 neighbours (outside the grid is not free), plus the
/// interior lattice; checked against the neighbourhood read cell by cell on random boxes.
TEST(CellGridPoints, BoundaryAndLatticeMatchTheNeighbourhoodCellByCell) {
  const double cell = 0.1;
  const Bounds region{Vec3(0, 0, 0), Vec3(2.3, 1.7, 1.1)};
  CellGrid g(region, cell, Vec3::Zero(), false, "grid");
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int n = 0; n < 12; ++n) {
    const Vec3 lo(u(rng) * 2.3, u(rng) * 1.7, u(rng) * 1.1);
    const Vec3 hi = lo + Vec3(u(rng), u(rng), u(rng)) * 0.9;
    g.fill(lo, hi, n % 4 != 3);
  }
  g.fill(Vec3(0, 0, 0), Vec3(1.2, 0.9, 0.7), true);  // blocks on the grid's faces, low and high
  g.fill(Vec3(1.4, 1.0, 0.5), Vec3(2.3, 1.7, 1.1), true);
  const double reach = 0.6;
  const int stride = g.interiorStride(reach);
  ASSERT_GT(stride, 1);
  const auto [nx, ny, nz] = g.dims();
  const auto at = [&](int i, int j, int k) {
    return g.blockedAt(Vec3(i + 0.5, j + 0.5, k + 0.5) * cell);
  };
  std::vector<Vec3> expected;
  for (int k = 0; k < nz; ++k) {
    for (int j = 0; j < ny; ++j) {
      for (int i = 0; i < nx; ++i) {
        if (!at(i, j, k)) continue;
        bool boundary = false;
        for (int d = 0; d < 27; ++d) {
          const int ii = i + d % 3 - 1, jj = j + d / 3 % 3 - 1, kk = k + d / 9 - 1;
          const bool inside = ii >= 0 && jj >= 0 && kk >= 0 && ii < nx && jj < ny && kk < nz;
          boundary = boundary || (inside && !at(ii, jj, kk));
        }
        if (boundary || (i % stride == 0 && j % stride == 0 && k % stride == 0)) {
          expected.push_back(Vec3(i + 0.5, j + 0.5, k + 0.5) * cell);
        }
      }
    }
  }
  const std::vector<Vec3> points = g.obstaclePoints(reach);
  ASSERT_EQ(points.size(), expected.size());
  for (std::size_t n = 0; n < points.size(); ++n) {
    EXPECT_LT((points[n] - expected[n]).norm(), 1e-9) << n;
  }
  EXPECT_GT(expected.size(), 100u);
  EXPECT_LT(expected.size(), g.blockedCount());
}

/// A tree too fine for the planning bounds is an error naming the limit, before any work.
TEST(Octomap, TooManyCellsForTheBoundsIsNamed) {
  OctomapOptions options;
  options.max_cells = 1000;
  try {
    parseOctomap(smallTree(), "fine.bt", kRegion, options);
    FAIL() << "accepted";
  } catch (const MapError& e) {
    EXPECT_NE(std::string(e.what()).find("fine.bt: the planning bounds hold more than 1000 cells"),
              std::string::npos)
        << e.what();
  }
}

TEST(Octomap, BadFilesNameTheProblem) {
  const std::string good = smallTree();
  const auto expectError = [](const std::string& bytes, const std::string& what) {
    try {
      parseOctomap(bytes, "bad.bt", kRegion, OctomapOptions{});
      ADD_FAILURE() << "accepted; expected " << what;
    } catch (const MapError& e) {
      EXPECT_NE(std::string(e.what()).find("bad.bt: "), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  expectError("PK\x03\x04 not a tree", "not an OctoMap file");
  expectError(good.substr(0, good.size() - 7), "truncated tree data");
  expectError(good.substr(0, 40), "truncated OctoMap header");
  std::string deep = "# Octomap OcTree binary file\nid OcTree\nsize 17\nres 0.1\ndata\n";
  for (int d = 0; d < 17; ++d) deep += std::string("\x03\x00", 2);
  expectError(deep, "deeper than 16");
  std::string sized = good;
  sized.replace(sized.find("size "), 5, "size 9");
  expectError(sized, "nodes, its header says");
  std::string res = good;
  res.replace(res.find("res "), 4, "res 1e9 ");
  expectError(res, "resolution");
  std::string id = good;
  id.replace(id.find("id OcTree"), 9, "id ColorOcTree");
  expectError(id, "only OcTree");
  std::string nan_ot = smallTree(true);
  const std::size_t data = nan_ot.find("data\n") + 5;
  const float nan = std::nanf("");
  std::memcpy(&nan_ot[data], &nan, sizeof nan);
  try {
    parseOctomap(nan_ot, "bad.ot", kRegion, OctomapOptions{});
    ADD_FAILURE() << "NaN occupancy accepted";
  } catch (const MapError& e) {
    EXPECT_NE(std::string(e.what()).find("non-finite occupancy"), std::string::npos) << e.what();
  }
}

TEST(VoxelMap, ReadsBlockedVoxelsAndBlocksOutsideTheMap) {
  const std::string text = "voxel 4 3 2\n1 1 0\n3 2 1\n";
  const Bounds region{Vec3(-1, -1, 0), Vec3(5, 4, 2)};
  const CellGrid g = parseVoxelMap(text, "m.3dmap", region, 1.0, Vec3::Zero(), 1);
  EXPECT_TRUE(g.blockedAt(Vec3(1.5, 1.5, 0.5)));
  EXPECT_TRUE(g.blockedAt(Vec3(3.5, 2.5, 1.5)));
  EXPECT_FALSE(g.blockedAt(Vec3(0.5, 0.5, 0.5)));
  EXPECT_TRUE(g.blockedAt(Vec3(-0.5, 0.5, 0.5))) << "outside the map's extent";
  EXPECT_TRUE(g.blockedAt(Vec3(4.5, 0.5, 0.5)));
  EXPECT_EQ(g.blockedCount(), 6u * 5u * 2u - 4u * 3u * 2u + 2u);
  const CellGrid shifted = parseVoxelMap(text, "m.3dmap", region, 0.5, Vec3(-1, -1, 0), 3);
  EXPECT_TRUE(shifted.blockedAt(Vec3(-0.25, -0.25, 0.25)));
  for (const char* bad : {"vox 1 1 1\n", "voxel 0 3 3\n", "voxel 2 2 2\n2 0 0\n",
                          "voxel 2 2 2\n1 x 0\n", "voxel 2 2 2\n1 1 1 1\n"}) {
    EXPECT_THROW(parseVoxelMap(bad, "m.3dmap", region, 1.0, Vec3::Zero(), 2), MapError) << bad;
  }
}

template <typename T>
void append(std::string& s, T v, bool big_endian = false) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  if (big_endian) std::reverse(b, b + sizeof(T));
  s.append(b, sizeof(T));
}

const std::vector<Vec3> kCloud{{1.5, -2.0, 0.25}, {3.0, 4.0, 5.0}};

TEST(PointCloud, PcdAsciiAndBinary) {
  const std::string head =
      "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z intensity\nSIZE 4 4 4 4\nTYPE F F F F\n"
      "COUNT 1 1 1 1\nWIDTH 2\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 2\n";
  EXPECT_EQ(
      parsePointCloud(head + "DATA ascii\n1.5 -2 0.25 7\n3 4 5 8\n", "a.pcd", CloudFormat::kPcd),
      kCloud);
  std::string bin = head + "DATA binary\n";
  for (const Vec3& p : kCloud) {
    for (int a = 0; a < 3; ++a) append(bin, static_cast<float>(p[a]));
    append(bin, 1.0F);
  }
  EXPECT_EQ(parsePointCloud(bin, "b.pcd", CloudFormat::kPcd), kCloud);
  EXPECT_THROW(parsePointCloud(bin.substr(0, bin.size() - 3), "b.pcd", CloudFormat::kPcd),
               MapError);
  EXPECT_THROW(
      parsePointCloud(head + "DATA ascii\nnan 0 0 1\n3 4 5 8\n", "n.pcd", CloudFormat::kPcd),
      MapError);
  EXPECT_THROW(parsePointCloud(head + "DATA binary_compressed\n", "c.pcd", CloudFormat::kPcd),
               MapError);
  std::string huge = head;
  huge.replace(huge.find("POINTS 2"), 8, "POINTS 99999999999");
  EXPECT_THROW(parsePointCloud(huge + "DATA binary\n", "h.pcd", CloudFormat::kPcd), MapError);
}

TEST(PointCloud, PlyAsciiAndBinaryBothEndians) {
  EXPECT_EQ(parsePointCloud("ply\nformat ascii 1.0\ncomment scan\nelement vertex 2\n"
                            "property float x\nproperty float y\nproperty float z\n"
                            "property uchar red\nelement face 0\n"
                            "property list uchar int vertex_indices\nend_header\n"
                            "1.5 -2 0.25 9\n3 4 5 9\n",
                            "a.ply", CloudFormat::kPly),
            kCloud);
  for (const bool big : {false, true}) {
    std::string s = std::string("ply\nformat ") +
                    (big ? "binary_big_endian" : "binary_little_endian") +
                    " 1.0\nelement vertex 2\nproperty double x\nproperty short label\n"
                    "property double y\nproperty double z\nend_header\n";
    for (const Vec3& p : kCloud) {
      append(s, p.x(), big);
      append(s, static_cast<std::int16_t>(-3), big);
      append(s, p.y(), big);
      append(s, p.z(), big);
    }
    EXPECT_EQ(parsePointCloud(s, "b.ply", CloudFormat::kPly), kCloud) << big;
    EXPECT_THROW(parsePointCloud(s.substr(0, s.size() - 1), "b.ply", CloudFormat::kPly), MapError);
  }
  EXPECT_THROW(parsePointCloud("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n"
                               "end_header\n1\n",
                               "xy.ply", CloudFormat::kPly),
               MapError);
  EXPECT_THROW(parsePointCloud("plx\n", "m.ply", CloudFormat::kPly), MapError);
}

TEST(PointCloud, FormatFollowsTheFileName) {
  EXPECT_EQ(cloudFormatOf("scan.PCD"), CloudFormat::kPcd);
  EXPECT_EQ(cloudFormatOf("dir/scan.ply"), CloudFormat::kPly);
  EXPECT_EQ(cloudFormatOf("scan.xyz"), CloudFormat::kText);
}

TEST(MapFile, MissingFileIsNamed) {
  try {
    readMapFile("/nonexistent/map.bt");
    FAIL();
  } catch (const MapError& e) {
    EXPECT_STREQ(e.what(), "/nonexistent/map.bt: map file does not exist");
  }
}

/// A directory of this test's own (tests of this binary may run in parallel under ctest -j).
std::string testDir() {
  const std::string dir = ::testing::TempDir() + "/maps_" +
                          ::testing::UnitTest::GetInstance()->current_test_info()->name();
  std::filesystem::create_directories(dir);
  return dir;
}

/// A scenario around the small tree, written next to its map file.
std::string writeScenario(const std::string& name, const std::string& obstacle,
                          const std::string& start = "[0, 0, 1.5]", double spacing = 0.13) {
  const std::string dir = testDir();
  std::ofstream(dir + "/small.bt", std::ios::binary) << smallTree();
  std::ofstream(dir + "/other.bt", std::ios::binary) << smallTree(true);
  std::ofstream(dir + "/" + name + ".yaml")
      << "name: " << name << "\nbounds: {min: [-1.9, -1.9, 1.1], max: [1.9, 1.9, 1.9]}\n"
      << "obstacles:\n  - " << obstacle << "\nobstacle_point_spacing_m: " << spacing
      << "\nvehicle_limits: {size_m: 0.2, v_max_mps: 0.5, a_max_mps2: 1.0, reaction_time_s: 0.1}"
      << "\nroadmap: {seed: 1, samples: 50, k_neighbours: 8, max_edge_length_m: 2}\n"
      << "separation_m: 0.5\nvehicles:\n  - {id: 1, start: " << start
      << ", goal: [0.5, -0.5, 1.5]}\n";
  return dir + "/" + name + ".yaml";
}

TEST(MapScenario, OctomapObstacleLoads) {
  const config::Scenario s =
      config::loadScenario(writeScenario("oct", "octomap: {file: small.bt, unknown: occupied}"));
  ASSERT_EQ(s.obstacles.size(), 1u);
  EXPECT_FALSE(std::get<env::PointCloud>(s.obstacles[0]).points_m.empty());
}

TEST(MapScenario, BadMapFieldsAreNamed) {
  const auto message = [](const std::string& path) -> std::string {
    try {
      config::loadScenario(path);
    } catch (const config::ScenarioError& e) {
      return e.what();
    }
    return "accepted";
  };
  EXPECT_NE(message(writeScenario("u", "octomap: {file: small.bt, unknown: maybe}"))
                .find("obstacles[0].octomap.unknown: must be occupied or free (maybe)"),
            std::string::npos);
  EXPECT_NE(message(writeScenario("t", "octomap: {file: small.bt, occupancy_threshold: 1.5}"))
                .find("occupancy_threshold: must lie in (0, 1)"),
            std::string::npos);
  EXPECT_NE(message(writeScenario("m", "octomap: {file: missing.bt}"))
                .find("obstacles[0].octomap.file: "),
            std::string::npos);
  EXPECT_NE(message(writeScenario("s", "octomap: {file: small.bt}", "[0, 0, 1.5]", 0.05))
                .find("obstacle_point_spacing_m: must be at least"),
            std::string::npos);
  EXPECT_NE(message(writeScenario("k", "octomap: {file: small.bt, colour: red}"))
                .find("obstacles[0].octomap.colour: unknown key"),
            std::string::npos);
  EXPECT_NE(message(writeScenario("c",
                                  "octomap: {file: small.bt, crop: {min: [1, 1, 1], "
                                  "max: [0, 2, 2]}}"))
                .find("crop.max: must exceed min"),
            std::string::npos);
  std::string jps = writeScenario("jps", "octomap: {file: small.bt}");
  std::ofstream(jps, std::ios::app) << "planner: jps\n";
  EXPECT_NE(message(jps).find("planner: octomap and voxel_map obstacles need planner prm (jps)"),
            std::string::npos)
      << message(jps);
  EXPECT_NE(message(writeScenario("vm",
                                  "voxel_map: {file: small.bt, voxel_size_m: 1, "
                                  "origin: [0, 0, 0]}"))
                .find("not a MovingAI 3D map"),
            std::string::npos);
}

/// fr079_corridor6 with occupancy_threshold 0.98: geb079.bt's occupied leaves hold 0.971, so no
/// wall of the scan would be an obstacle. The scenario is rejected naming the field and the file.
TEST(MapScenario, Geb079ThresholdAboveItsLeavesIsRejected) {
  const std::string maps_dir = std::string(SWARM_SOURCE_DIR) + "/configs/maps";
  std::ifstream in(std::string(SWARM_SOURCE_DIR) + "/configs/scenarios/fr079_corridor6.yaml");
  std::stringstream text;
  text << in.rdbuf();
  std::string yaml = text.str();
  const std::string from = "file: ../maps/geb079.bt, occupancy_threshold: 0.5";
  ASSERT_NE(yaml.find(from), std::string::npos);
  yaml.replace(yaml.find(from), from.size(),
               "file: " + maps_dir + "/geb079.bt, occupancy_threshold: 0.98");
  const std::string path = testDir() + "/fr079_098.yaml";
  std::ofstream(path) << yaml;
  try {
    config::loadScenario(path);
    FAIL() << "occupancy_threshold 0.98 accepted on geb079.bt";
  } catch (const config::ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find(path + ": obstacles[0].octomap.file: " + maps_dir +
                                         "/geb079.bt: occupancy_threshold 0.980000 is above the "
                                         "highest occupancy a leaf of this tree holds (0.971"),
              std::string::npos)
        << e.what();
  }
}

TEST(MapScenario, StartInUnknownSpaceIsRejected) {
  const std::string path = testDir() + "/unk.yaml";
  std::ofstream(testDir() + "/small.bt", std::ios::binary) << smallTree();
  std::ofstream(path) << "name: unk\nbounds: {min: [-1.9, -1.9, 0.1], max: [1.9, 1.9, 1.9]}\n"
                         "obstacles:\n  - octomap: {file: small.bt}\n"
                         "obstacle_point_spacing_m: 0.13\n"
                         "vehicle_limits: {size_m: 0.2, v_max_mps: 0.5, a_max_mps2: 1.0, "
                         "reaction_time_s: 0.1}\n"
                         "roadmap: {seed: 1, samples: 10, k_neighbours: 8, max_edge_length_m: 2}\n"
                         "separation_m: 0.5\nvehicles:\n"
                         "  - {id: 1, start: [-1.5, 1.5, 0.5], goal: [0.5, -0.5, 1.5]}\n";
  try {
    config::loadScenario(path);
    FAIL() << "start in unknown space accepted";
  } catch (const config::ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("vehicles[0].start: in occupied or unknown space of "
                                         "obstacles entry 0"),
              std::string::npos)
        << e.what();
  }
}

/// Different map content gives a different roadmap digest even when no milestone is placed.
TEST(MapScenario, MapContentEntersTheRoadmapDigest) {
  const config::Scenario a = config::loadScenario(writeScenario("da", "octomap: {file: small.bt}"));
  const config::Scenario b = config::loadScenario(
      writeScenario("db", "octomap: {file: small.bt, crop: {min: [-2, -2, 1], max: [0.9, 2, 2]}}"));
  roadmap::RoadmapOptions none;
  none.samples = 0;
  const env::ClearanceMap ma(a.obstacles, a.obstacle_point_spacing_m);
  const env::ClearanceMap mb(b.obstacles, b.obstacle_point_spacing_m);
  EXPECT_NE(roadmap::buildRoadmap(a.bounds, ma, 0.3, none).digest(),
            roadmap::buildRoadmap(b.bounds, mb, 0.3, none).digest());
  EXPECT_EQ(roadmap::buildRoadmap(a.bounds, ma, 0.3, none).digest(),
            roadmap::buildRoadmap(a.bounds, ma, 0.3, none).digest());
}

TEST(MapScenario, PointCloudCropKeepsOnlyPointsInside) {
  const std::string dir = testDir();
  std::ofstream(dir + "/crop.xyz") << "1 1 1.5\n-1 -1 1.5\n";
  const config::Scenario s = config::loadScenario(
      writeScenario("pc", "point_cloud: {file: crop.xyz, crop: {min: [0, 0, 0], max: [2, 2, 2]}}"));
  EXPECT_EQ(std::get<env::PointCloud>(s.obstacles[0]).points_m, (std::vector<Vec3>{{1, 1, 1.5}}));
}

}  // namespace
}  // namespace swarm::maps
