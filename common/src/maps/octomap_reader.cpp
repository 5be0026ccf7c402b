#include <octomap/AbstractOcTree.h>
#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <sstream>

#include "swarm/maps/maps.h"

namespace swarm::maps {
namespace {

/// First line of a binary tree (`.bt`, OctoMap's writeBinary).
constexpr const char* kBinaryHeader = "# Octomap OcTree binary file";
/// First line of a full tree (`.ot`, OctoMap's write).
constexpr const char* kFullHeader = "# Octomap OcTree file";
/// OcTree's fixed depth: leaves lie at depth 16 or above.
constexpr int kTreeDepth = 16;
/// Coarsest and finest resolutions accepted, metres: outside is not a map of a flight.
constexpr double kMinResolution = 1e-3;
constexpr double kMaxResolution = 100.0;

struct Header {
  bool binary = true;
  std::string id;
  long long size = -1;
  double res = 0.0;
  std::size_t data_offset = 0;  ///< first byte of the node data
};

[[noreturn]] void bad(const std::string& name, const std::string& problem) {
  throw MapError(name + ": " + problem);
}

/// Parses the text header as OctoMap's readHeader does, but rejects what it would only warn of.
Header readHeader(const std::string& bytes, const std::string& name) {
  Header h;
  const std::size_t eol = bytes.find('\n');
  const std::string first = bytes.substr(0, eol);
  if (first.rfind(kBinaryHeader, 0) == 0) {
    h.binary = true;
  } else if (first.rfind(kFullHeader, 0) == 0) {
    h.binary = false;
  } else {
    bad(name, "not an OctoMap file (first line must be \"" + std::string(kBinaryHeader) +
                  "\" or \"" + kFullHeader + "\")");
  }
  if (eol == std::string::npos) bad(name, "truncated OctoMap header (no data)");
  std::size_t pos = eol + 1;
  bool have_res = false;
  while (true) {
    const std::size_t end = bytes.find('\n', pos);
    if (end == std::string::npos) bad(name, "truncated OctoMap header (no \"data\" line)");
    const std::string line = bytes.substr(pos, end - pos);
    pos = end + 1;
    std::istringstream ls(line);
    std::string key;
    if (!(ls >> key) || key[0] == '#') continue;
    if (key == "data") break;
    if (key == "id") {
      ls >> h.id;
    } else if (key == "size") {
      if (!(ls >> h.size) || h.size < 1) bad(name, "bad tree size in header (" + line + ")");
    } else if (key == "res") {
      if (!(ls >> h.res)) bad(name, "bad resolution in header (" + line + ")");
      have_res = true;
    } else {
      bad(name, "unknown OctoMap header keyword (" + key + ")");
    }
  }
  if (h.id != "OcTree") bad(name, "only OcTree maps are supported (id \"" + h.id + "\")");
  if (h.size < 1) bad(name, "header has no tree size");
  if (!have_res || !std::isfinite(h.res) || h.res < kMinResolution || h.res > kMaxResolution) {
    bad(name, "resolution must be in 0.001..100 m (" + std::to_string(h.res) + ")");
  }
  h.data_offset = pos;
  return h;
}

/// Walks the node data as OctoMap will read it, without trusting it: every node must be there,
/// no node may lie deeper than 16, and the node count must match the header. OctoMap's own
/// reader checks none of this (it recurses on garbage past the end of a truncated file).
void checkNodes(const std::string& bytes, const Header& h, const std::string& name) {
  std::vector<int> pending{0};  // depths of the nodes still to read
  std::size_t pos = h.data_offset;
  long long nodes = 0;
  while (!pending.empty()) {
    const int depth = pending.back();
    pending.pop_back();
    ++nodes;
    if (nodes > h.size) bad(name, "tree holds more nodes than its header says");
    if (h.binary) {
      if (bytes.size() - pos < 2)
        bad(name, "truncated tree data (node " + std::to_string(nodes) + ")");
      const auto lo = static_cast<unsigned char>(bytes[pos]);
      const auto hi = static_cast<unsigned char>(bytes[pos + 1]);
      pos += 2;
      for (int c = 0; c < 8; ++c) {
        const unsigned bits = (c < 4 ? lo >> (2 * c) : hi >> (2 * (c - 4))) & 3u;
        if (bits == 0) continue;  // unknown child: no node
        // A leaf child may lie at depth 16; an inner child's own children would lie deeper.
        if (depth + 1 > kTreeDepth || (bits == 3u && depth + 1 >= kTreeDepth)) {
          bad(name, "tree deeper than 16 levels");
        }
        if (bits == 3u) {
          pending.push_back(depth + 1);  // its two bytes follow, counted when read
        } else if (++nodes > h.size) {
          bad(name, "tree holds more nodes than its header says");
        }
      }
    } else {
      if (bytes.size() - pos < sizeof(float) + 1) {
        bad(name, "truncated tree data (node " + std::to_string(nodes) + ")");
      }
      float log_odds = 0.0F;
      std::memcpy(&log_odds, bytes.data() + pos, sizeof(float));
      if (!std::isfinite(log_odds)) {
        bad(name, "node " + std::to_string(nodes) + " has a non-finite occupancy");
      }
      const auto children = static_cast<unsigned char>(bytes[pos + sizeof(float)]);
      pos += sizeof(float) + 1;
      for (int c = 0; c < 8; ++c) {
        if (!((children >> c) & 1u)) continue;
        if (depth + 1 > kTreeDepth) bad(name, "tree deeper than 16 levels");
        pending.push_back(depth + 1);
      }
    }
  }
  if (nodes != h.size) {
    bad(name,
        "tree has " + std::to_string(nodes) + " nodes, its header says " + std::to_string(h.size));
  }
}

std::unique_ptr<octomap::OcTree> readTree(const std::string& bytes, const Header& h,
                                          const std::string& name) {
  std::istringstream in(bytes);
  if (h.binary) {
    auto tree = std::make_unique<octomap::OcTree>(h.res);
    if (!tree->readBinary(in)) bad(name, "OctoMap could not read the binary tree");
    return tree;
  }
  std::unique_ptr<octomap::AbstractOcTree> any(octomap::AbstractOcTree::read(in));
  auto* tree = dynamic_cast<octomap::OcTree*>(any.get());
  if (tree == nullptr) bad(name, "OctoMap could not read the tree");
  any.release();
  return std::unique_ptr<octomap::OcTree>(tree);
}

/// Rejects an occupancy threshold that no leaf of the tree can fall on either side of. A leaf's
/// log-odds lie between the tree's clamping limits (a `.bt` file stores only occupied or free:
/// OctoMap reads them as exactly those limits, 0.971 and 0.1192 by default; a `.ot` file stores
/// each leaf's value, which may lie beyond them). Above the highest, every leaf is free and the
/// scanned walls vanish; at or below the lowest, every leaf is occupied and the scan is solid.
void checkThreshold(const octomap::OcTree& tree, double threshold, const std::string& name) {
  float lo = tree.getClampingThresMinLog();
  float hi = tree.getClampingThresMaxLog();
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    lo = std::min(lo, it->getLogOdds());
    hi = std::max(hi, it->getLogOdds());
  }
  // isNodeOccupied's own test: log-odds >= the threshold's log-odds (as float).
  const float t = tree.getOccupancyThresLog();
  if (t > hi) {
    bad(name, "occupancy_threshold " + std::to_string(threshold) +
                  " is above the highest occupancy a leaf of this tree holds (" +
                  std::to_string(octomap::probability(hi)) +
                  "; a .bt file's occupied leaves read as OctoMap's clamping maximum): no leaf "
                  "would be occupied");
  }
  if (t <= lo) {
    bad(name, "occupancy_threshold " + std::to_string(threshold) +
                  " is at or below the lowest occupancy a leaf of this tree holds (" +
                  std::to_string(octomap::probability(lo)) +
                  "; a .bt file's free leaves read as OctoMap's clamping minimum): every leaf "
                  "would be occupied");
  }
}

}  // namespace

CellGrid parseOctomap(const std::string& bytes, const std::string& name, const Bounds& region,
                      const OctomapOptions& options) {
  if (!(options.occupancy_threshold > 0.0 && options.occupancy_threshold < 1.0)) {
    bad(name, "occupancy_threshold must lie in (0, 1) (" +
                  std::to_string(options.occupancy_threshold) + ")");
  }
  const Header h = readHeader(bytes, name);
  checkNodes(bytes, h, name);
  const std::unique_ptr<octomap::OcTree> tree = readTree(bytes, h, name);
  tree->setOccupancyThres(options.occupancy_threshold);
  checkThreshold(*tree, options.occupancy_threshold, name);
  CellGrid grid(region, h.res, Vec3::Zero(), options.unknown == UnknownSpace::kOccupied, name,
                options.max_cells);
  for (auto it = tree->begin_leafs(), end = tree->end_leafs(); it != end; ++it) {
    const octomap::point3d c = it.getCoordinate();
    const double half = it.getSize() / 2.0;
    const Vec3 centre(c.x(), c.y(), c.z());
    const Vec3 lo = centre - Vec3::Constant(half);
    const Vec3 hi = centre + Vec3::Constant(half);
    if ((hi.array() < region.min_m.array()).any() || (lo.array() > region.max_m.array()).any()) {
      continue;
    }
    grid.fill(lo, hi, tree->isNodeOccupied(*it));
  }
  return grid;
}

}  // namespace swarm::maps
