#include <cmath>
#include <cstdlib>

#include "swarm/maps/maps.h"

namespace swarm::maps {
namespace {

/// Largest side of a MovingAI map accepted, voxels (the published maps are below 1,100).
constexpr long kMaxSide = 100000;

[[noreturn]] void bad(const std::string& name, const std::string& problem) {
  throw MapError(name + ": " + problem);
}

/// Reads one non-negative integer at p (skipping blanks, not line ends); false if none.
bool readInt(const char*& p, const char* end, long& out) {
  while (p < end && (*p == ' ' || *p == '\t' || *p == '\r')) ++p;
  if (p == end || *p < '0' || *p > '9') return false;
  long v = 0;
  while (p < end && *p >= '0' && *p <= '9') {
    v = v * 10 + (*p - '0');
    if (v > kMaxSide * 16) return false;
    ++p;
  }
  out = v;
  return true;
}

}  // namespace

CellGrid parseVoxelMap(const std::string& bytes, const std::string& name, const Bounds& region,
                       double voxel_size_m, const Vec3& origin_m, int cells_per_voxel) {
  if (!(voxel_size_m > 0.0) || !std::isfinite(voxel_size_m)) {
    bad(name, "voxel_size_m must be positive (" + std::to_string(voxel_size_m) + ")");
  }
  if (cells_per_voxel < 1 || cells_per_voxel > 64) {
    bad(name, "cells per voxel must be in 1..64 (" + std::to_string(cells_per_voxel) + ")");
  }
  if (bytes.rfind("voxel ", 0) != 0) bad(name, "not a MovingAI 3D map (first word must be voxel)");
  const char* p = bytes.data() + 6;
  const char* end = bytes.data() + bytes.size();
  long dims[3] = {0, 0, 0};
  for (long& d : dims) {
    if (!readInt(p, end, d) || d < 1 || d > kMaxSide) {
      bad(name, "map size must be three integers in 1..100000");
    }
  }
  CellGrid grid(region, voxel_size_m / cells_per_voxel, origin_m, false, name);
  // Outside the map's extent every voxel is blocked (the format's rule): block the region's
  // slabs beyond each face of the map.
  const Vec3 map_max = origin_m + Vec3(dims[0], dims[1], dims[2]) * voxel_size_m;
  const Vec3 far = Vec3::Constant(1e300);
  for (int a = 0; a < 3; ++a) {
    Vec3 lo = -far, hi = far;
    hi[a] = origin_m[a];
    grid.fill(lo, hi, true);
    lo[a] = map_max[a];
    hi[a] = far[a];
    grid.fill(lo, hi, true);
  }
  long line = 1;
  while (true) {
    while (p < end && (*p == ' ' || *p == '\t' || *p == '\r')) ++p;
    if (p < end && *p != '\n')
      bad(name, "line " + std::to_string(line) + ": junk after the values");
    if (p == end) break;
    ++p;
    ++line;
    while (p < end && (*p == ' ' || *p == '\t' || *p == '\r')) ++p;
    if (p == end) break;
    if (*p == '\n') continue;
    long v[3] = {0, 0, 0};
    for (int a = 0; a < 3; ++a) {
      if (!readInt(p, end, v[a]) || v[a] >= dims[a]) {
        bad(name, "line " + std::to_string(line) + ": voxel must be three integers inside the " +
                      std::to_string(dims[0]) + "x" + std::to_string(dims[1]) + "x" +
                      std::to_string(dims[2]) + " map");
      }
    }
    const Vec3 lo = origin_m + Vec3(v[0], v[1], v[2]) * voxel_size_m;
    grid.fill(lo, lo + Vec3::Constant(voxel_size_m), true);
  }
  return grid;
}

}  // namespace swarm::maps
