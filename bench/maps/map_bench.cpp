/// swarm_bench_maps (issue 16): loading a map file and building the clearance map's KD-tree.
///
/// For geb079.bt (the FR-079 corridor scan, scenario fr079_corridor6) and a crop of the MovingAI
/// DA1 voxel map (da1_crop6): load the scenario (read the map, lay out its cells, make the
/// obstacle points, validate), then build the ClearanceMap's KD-tree over the points; against
/// the baseline in the same run: the same points written to an `x y z` text file, read back as
/// a point cloud and built into a ClearanceMap. Reports wall times (best of
/// `--repeats`), point counts and memory (resident-set growth, and the bytes the points and the
/// cell grid hold). Prints one JSON object.

#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>

#include "swarm/config/scenario.h"
#include "swarm/env/clearance_map.h"
#include "swarm/maps/maps.h"

namespace {

using swarm::Vec3;
namespace maps = swarm::maps;

/// Resident set size of this process, bytes (from /proc/self/statm).
double residentBytes() {
  std::ifstream in("/proc/self/statm");
  double pages = 0.0, resident = 0.0;
  in >> pages >> resident;
  return resident * 4096.0;
}

/// Best wall time of `repeats` runs of f, seconds.
double bestOf(int repeats, const std::function<void()>& f) {
  double best = 1e300;
  for (int i = 0; i < repeats; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    best = std::min(best,
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  return best;
}

/// Loads one shipped scenario (its map becomes obstacle points) and builds its clearance map,
/// then does the same from the points written to a text file.
nlohmann::json run(const std::string& scenario_path, int repeats, const std::string& tmp_dir) {
  std::vector<Vec3> points;
  double spacing_m = 0.0;
  std::string name;
  const double rss0 = residentBytes();
  const double load_s = bestOf(repeats, [&] {
    const swarm::config::Scenario s = swarm::config::loadScenario(scenario_path);
    points = std::get<swarm::env::PointCloud>(s.obstacles.at(0)).points_m;
    spacing_m = s.obstacle_point_spacing_m;
    name = s.name;
  });
  double rss_map = 0.0;
  const double build_s = bestOf(repeats, [&] {
    const swarm::env::ClearanceMap map({swarm::env::PointCloud{points}}, spacing_m);
    rss_map = residentBytes() - rss0;
  });
  const std::string text = tmp_dir + "/" + name + ".xyz";
  {
    std::ofstream out(text);
    out << std::setprecision(17);
    for (const Vec3& p : points) out << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
  }
  std::vector<Vec3> again;
  const double text_load_s = bestOf(repeats, [&] {
    again = maps::parsePointCloud(maps::readMapFile(text), text, maps::CloudFormat::kText);
  });
  const double text_build_s = bestOf(repeats, [&] {
    const swarm::env::ClearanceMap map({swarm::env::PointCloud{again}}, spacing_m);
  });
  const double text_bytes = static_cast<double>(std::filesystem::file_size(text));
  std::filesystem::remove(text);
  return {{"scenario", name},
          {"obstacle_points", points.size()},
          {"load_s", load_s},
          {"kd_build_s", build_s},
          {"load_plus_build_s", load_s + build_s},
          {"text_points", again.size()},
          {"text_file_bytes", text_bytes},
          {"text_load_s", text_load_s},
          {"text_kd_build_s", text_build_s},
          {"text_load_plus_build_s", text_load_s + text_build_s},
          {"ratio_map_over_text", (load_s + build_s) / (text_load_s + text_build_s)},
          {"points_bytes", points.size() * sizeof(Vec3)},
          {"rss_growth_bytes_with_kd_tree", rss_map}};
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("Map load + KD-tree build time and memory against a text point file, same run");
  std::string source_dir = SWARM_SOURCE_DIR;
  int repeats = 3;
  app.add_option("--source-dir", source_dir, "repository root");
  app.add_option("--repeats", repeats, "runs per measurement; the best is reported");
  CLI11_PARSE(app, argc, argv);
  const std::string tmp = std::filesystem::temp_directory_path().string();
  nlohmann::json out = nlohmann::json::array();
  for (const char* scenario : {"fr079_corridor6", "da1_crop6"}) {
    out.push_back(run(source_dir + "/configs/scenarios/" + scenario + ".yaml", repeats, tmp));
  }
  std::cout << out.dump(2) << std::endl;
  return 0;
}
