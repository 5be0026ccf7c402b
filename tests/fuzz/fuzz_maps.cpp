/// libFuzzer harness for the map readers (issue 16, hostile map files): the first byte picks
/// the reader (OctoMap tree, PCD, PLY, text cloud, MovingAI voxel map), the rest is the file.
/// Each either returns its content or throws MapError; any other exception, a crash or a
/// sanitizer report is a finding.

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "swarm/maps/maps.h"

/// libFuzzer entry point: byte 0 selects the reader, bytes 1.. are the map file.
extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::string bytes(reinterpret_cast<const char*>(data) + 1, size - 1);
  // A small region and a small cell limit keep every grid small whatever resolution a tree
  // claims (a finer tree hits the limit); the readers' own checks are what is fuzzed.
  const swarm::Bounds region{swarm::Vec3(-4, -4, -1), swarm::Vec3(4, 4, 3)};
  swarm::maps::OctomapOptions octomap;
  octomap.max_cells = std::size_t{1} << 22;
  try {
    switch (data[0] % 5) {
      case 0:
        swarm::maps::parseOctomap(bytes, "fuzz.bt", region, octomap).obstaclePoints(0.5);
        break;
      case 1:
        swarm::maps::parsePointCloud(bytes, "fuzz.pcd", swarm::maps::CloudFormat::kPcd);
        break;
      case 2:
        swarm::maps::parsePointCloud(bytes, "fuzz.ply", swarm::maps::CloudFormat::kPly);
        break;
      case 3:
        swarm::maps::parsePointCloud(bytes, "fuzz.xyz", swarm::maps::CloudFormat::kText);
        break;
      default:
        swarm::maps::parseVoxelMap(bytes, "fuzz.3dmap", region, 0.5, swarm::Vec3(-2, -2, 0), 2)
            .obstaclePoints(0.6);
        break;
    }
  } catch (const swarm::maps::MapError&) {
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz_maps finding: undocumented exception: %s\n", e.what());
    std::abort();
  } catch (...) {
    std::fprintf(stderr, "fuzz_maps finding: non-std exception\n");
    std::abort();
  }
  return 0;
}
