#pragma once
/// Shared-seed probabilistic roadmap: every vehicle builds the bit-identical graph.

#include <cstdint>
#include <string>
#include <vector>

#include "swarm/core/types.h"
#include "swarm/env/clearance_map.h"

namespace swarm::roadmap {

/// Parameters of the roadmap; equal options, bounds and obstacles give equal roadmaps.
struct RoadmapOptions {
  std::uint64_t seed = 1;
  int samples = 2000;                   ///< collision-free milestones to place
  int k_neighbours = 10;                ///< candidate edges per milestone (k-nearest)
  double max_edge_length_m = 5.0;       ///< longer candidate edges are discarded
  int max_sample_attempts_factor = 50;  ///< give up after samples·factor draws
};

/// Undirected roadmap in compressed adjacency form.
struct Roadmap {
  std::vector<Vec3> nodes;
  /// Edge list with a < b, sorted; the digest covers nodes and edges.
  std::vector<std::pair<std::uint32_t, std::uint32_t>> edges;
  /// CSR adjacency: neighbours of node i are adj[adj_begin[i] .. adj_begin[i+1]).
  std::vector<std::uint32_t> adj_begin;
  std::vector<std::uint32_t> adj;
  std::vector<double> adj_length_m;

  /// FNV-1a 64 of the obstacle points the roadmap was built against (IEEE bits, in order), so
  /// vehicles flying different map files are told apart even where their graphs coincide.
  std::uint64_t obstacles_digest = 0;

  /// FNV-1a 64 over obstacles_digest, the node coordinates (IEEE bits) and the sorted edge
  /// list, as 16 hex digits.
  std::string digest() const;
  /// Rebuilds the CSR arrays from `edges`.
  void rebuildAdjacency();
  /// Removes every node with clearance < d_safe_m and every edge whose segment is no longer free
  /// (a newly detected static obstacle, thesis §3.4). Node indices are kept, so every vehicle
  /// that applies the same update holds the same roadmap. Returns the number of edges removed.
  std::size_t removeBlocked(const env::ClearanceMap& map, double d_safe_m);
};

/// Samples `samples` free milestones uniformly in the bounds (SeededRng, in order), then
/// connects each to its k nearest (nanoflann) where the edge is short enough and free.
/// Deterministic: single-threaded sampling, fixed tie-breaking; edge checks may run on
/// `threads` workers without changing the result.
Roadmap buildRoadmap(const Bounds& bounds, const env::ClearanceMap& map, double d_safe_m,
                     const RoadmapOptions& options, int threads = 1);

/// KD-tree over roadmap nodes for nearest-node queries.
class NodeIndex {
 public:
  explicit NodeIndex(const std::vector<Vec3>& nodes);
  ~NodeIndex();
  NodeIndex(NodeIndex&&) noexcept;
  NodeIndex& operator=(NodeIndex&&) noexcept;
  /// Up to k nearest node indices to p, nearest first (ties by index).
  std::vector<std::uint32_t> nearest(const Vec3& p, std::size_t k) const;

 private:
  struct Tree;
  std::unique_ptr<Tree> tree_;
};

}  // namespace swarm::roadmap
