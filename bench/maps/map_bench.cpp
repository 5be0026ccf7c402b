/// swarm_bench_maps (issue 16): loading a map file and building the clearance map's KD-tree.
///
/// For geb079.bt (the FR-079 corridor scan, scenario fr079_corridor6) and a crop of the MovingAI
/// DA1 voxel map (da1_crop6): load the scenario (read the map, lay out its cells, make the
/// obstacle points, validate), then build the ClearanceMap's KD-tree over the points; against
/// the baseline in the same run: the same points written to an `x y z` text file, read back as
/// a point cloud and built into a ClearanceMap. Reports wall times (best of
/// `--repeats`), point counts and memory: the peak resident-set growth of one load + build, for
/// the map and for the text baseline alike, each in a child forked from the still-clean bench
/// process, and the bytes the points hold. Prints one JSON array.

#include <sys/wait.h>
#include <unistd.h>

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
#include <stdexcept>

#include "swarm/config/scenario.h"
#include "swarm/env/clearance_map.h"
#include "swarm/maps/maps.h"

namespace {

using swarm::Vec3;
namespace maps = swarm::maps;

/// A field of /proc/self/status (VmRSS, VmHWM: given in kB there), bytes; -1 when absent.
double statusBytes(const std::string& key) {
  std::ifstream in("/proc/self/status");
  for (std::string line; std::getline(in, line);) {
    if (line.rfind(key + ":", 0) == 0) return std::stod(line.substr(key.size() + 1)) * 1024.0;
  }
  return -1.0;
}

/// Runs f once in a child forked from this process and returns what it returns. Throws
/// std::runtime_error when the child fails.
double inChild(const std::function<double()>& f) {
  int fds[2];
  if (pipe(fds) != 0) throw std::runtime_error("pipe failed");
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    close(fds[0]);
    double v = -1.0;
    try {
      v = f();
    } catch (const std::exception& e) {
      std::fprintf(stderr, "swarm_bench_maps: %s\n", e.what());
    }
    const bool sent = write(fds[1], &v, sizeof(v)) == static_cast<ssize_t>(sizeof(v));
    _exit(sent && v >= 0.0 ? 0 : 1);
  }
  close(fds[1]);
  double v = -1.0;
  const bool got = read(fds[0], &v, sizeof(v)) == static_cast<ssize_t>(sizeof(v));
  close(fds[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  if (!got || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    throw std::runtime_error("a measuring child failed");
  }
  return v;
}

/// Peak resident-set growth of running f once, bytes: in a child (inChild) that resets its peak
/// to its resident set (writing 5 to /proc/self/clear_refs), runs f and reports its peak minus
/// its resident set before f. A fresh child per measurement, forked before this process has
/// loaded any map, so memory an allocator kept from earlier work neither hides growth nor adds
/// to it, and map and baseline are measured alike.
double peakGrowthBytes(const std::function<void()>& f) {
  return inChild([&] {
    if (!(std::ofstream("/proc/self/clear_refs") << "5")) {
      throw std::runtime_error("cannot reset the peak resident set (/proc/self/clear_refs)");
    }
    const double before = statusBytes("VmRSS");
    f();
    return statusBytes("VmHWM") - before;
  });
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

/// The shipped scenario's obstacle points (its map's) and its point spacing.
struct Loaded {
  std::vector<Vec3> points;
  double spacing_m = 0.0;
  std::string name;
};

/// Loads the scenario: its map read, laid out as cells and made into obstacle points.
Loaded load(const std::string& scenario_path) {
  const swarm::config::Scenario s = swarm::config::loadScenario(scenario_path);
  return {std::get<swarm::env::PointCloud>(s.obstacles.at(0)).points_m, s.obstacle_point_spacing_m,
          s.name};
}

/// Writes points as `x y z` lines (17 digits) to path.
void writeText(const std::vector<Vec3>& points, const std::string& path) {
  std::ofstream out(path);
  out << std::setprecision(17);
  for (const Vec3& p : points) out << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
}

/// The text baseline's path for a scenario.
std::string textPath(const std::string& tmp_dir, const std::string& scenario) {
  return tmp_dir + "/swarm_bench_maps_" + scenario + ".xyz";
}

/// Peak resident-set growth of one load + KD-tree build of the map, and of the same points from
/// the text file, then of the loads alone (written first by a child of its own, which also reports
/// the point spacing). Run before any timing.
nlohmann::json measureMemory(const std::string& scenario_path, const std::string& text) {
  const double spacing_m = inChild([&] {
    const Loaded l = load(scenario_path);
    writeText(l.points, text);
    return l.spacing_m;
  });
  const double map_peak = peakGrowthBytes([&] {
    const Loaded l = load(scenario_path);
    const swarm::env::ClearanceMap map({swarm::env::PointCloud{l.points}}, l.spacing_m);
  });
  const double text_peak = peakGrowthBytes([&] {
    const std::vector<Vec3> points =
        maps::parsePointCloud(maps::readMapFile(text), text, maps::CloudFormat::kText);
    const swarm::env::ClearanceMap map({swarm::env::PointCloud{points}}, spacing_m);
  });
  // The readers alone: the KD-tree build, the same for both, can hide their difference.
  const double map_load_peak = peakGrowthBytes([&] { load(scenario_path); });
  const double text_load_peak = peakGrowthBytes(
      [&] { maps::parsePointCloud(maps::readMapFile(text), text, maps::CloudFormat::kText); });
  return {{"peak_rss_growth_bytes", map_peak},
          {"text_peak_rss_growth_bytes", text_peak},
          {"peak_rss_ratio_map_over_text", map_peak / text_peak},
          {"load_peak_rss_growth_bytes", map_load_peak},
          {"text_load_peak_rss_growth_bytes", text_load_peak},
          {"load_peak_rss_ratio_map_over_text", map_load_peak / text_load_peak}};
}

/// Load and KD-tree build times of the map and of the text baseline (best of `repeats`).
nlohmann::json measureTime(const std::string& scenario_path, const std::string& text, int repeats) {
  Loaded l;
  const double load_s = bestOf(repeats, [&] { l = load(scenario_path); });
  const double build_s = bestOf(repeats, [&] {
    const swarm::env::ClearanceMap map({swarm::env::PointCloud{l.points}}, l.spacing_m);
  });
  std::vector<Vec3> again;
  const double text_load_s = bestOf(repeats, [&] {
    again = maps::parsePointCloud(maps::readMapFile(text), text, maps::CloudFormat::kText);
  });
  const double text_build_s = bestOf(repeats, [&] {
    const swarm::env::ClearanceMap map({swarm::env::PointCloud{again}}, l.spacing_m);
  });
  return {{"scenario", l.name},
          {"obstacle_points", l.points.size()},
          {"load_s", load_s},
          {"kd_build_s", build_s},
          {"load_plus_build_s", load_s + build_s},
          {"text_points", again.size()},
          {"text_file_bytes", static_cast<double>(std::filesystem::file_size(text))},
          {"text_load_s", text_load_s},
          {"text_kd_build_s", text_build_s},
          {"text_load_plus_build_s", text_load_s + text_build_s},
          {"ratio_map_over_text", (load_s + build_s) / (text_load_s + text_build_s)},
          {"points_bytes", l.points.size() * sizeof(Vec3)}};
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
  const std::vector<std::string> scenarios = {"fr079_corridor6", "da1_crop6"};
  // Memory first, for every scenario, while this process has loaded nothing.
  std::vector<nlohmann::json> memory;
  for (const std::string& name : scenarios) {
    memory.push_back(
        measureMemory(source_dir + "/configs/scenarios/" + name + ".yaml", textPath(tmp, name)));
  }
  nlohmann::json out = nlohmann::json::array();
  for (std::size_t i = 0; i < scenarios.size(); ++i) {
    const std::string text = textPath(tmp, scenarios[i]);
    nlohmann::json row =
        measureTime(source_dir + "/configs/scenarios/" + scenarios[i] + ".yaml", text, repeats);
    row.update(memory[i]);
    std::filesystem::remove(text);
    out.push_back(row);
  }
  std::cout << out.dump(2) << std::endl;
  return 0;
}
