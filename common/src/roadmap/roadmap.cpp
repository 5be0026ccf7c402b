#include "swarm/roadmap/roadmap.h"

#include <algorithm>
#include <thread>

#include "kd_tree.h"
#include "swarm/core/hash.h"
#include "swarm/core/random.h"

namespace swarm::roadmap {

/// Heap-held (see detail::PointTree), so moving a NodeIndex keeps the index valid.
struct NodeIndex::Tree : detail::PointTree {
  using PointTree::PointTree;
};

NodeIndex::NodeIndex(const std::vector<Vec3>& nodes) : tree_(std::make_unique<Tree>(nodes)) {}
NodeIndex::~NodeIndex() = default;
NodeIndex::NodeIndex(NodeIndex&&) noexcept = default;
NodeIndex& NodeIndex::operator=(NodeIndex&&) noexcept = default;

std::vector<std::uint32_t> NodeIndex::nearest(const Vec3& p, std::size_t k) const {
  k = std::min(k, tree_->points().size());
  std::vector<std::uint32_t> idx(k);
  std::vector<double> d2(k);
  if (k == 0) return idx;
  const std::size_t found = tree_->nearest(p, k, idx.data(), d2.data());
  idx.resize(found);
  d2.resize(found);
  std::vector<std::size_t> order(found);
  for (std::size_t i = 0; i < found; ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return d2[a] != d2[b] ? d2[a] < d2[b] : idx[a] < idx[b];
  });
  std::vector<std::uint32_t> out(found);
  for (std::size_t i = 0; i < found; ++i) out[i] = idx[order[i]];
  return out;
}

std::string Roadmap::digest() const {
  Fnv1a64 h;
  h.add(obstacles_digest);
  h.add(static_cast<std::uint64_t>(nodes.size()));
  for (const Vec3& n : nodes) {
    h.add(n.x());
    h.add(n.y());
    h.add(n.z());
  }
  h.add(static_cast<std::uint64_t>(edges.size()));
  for (const auto& [a, b] : edges) {
    h.add(a);
    h.add(b);
  }
  return h.hex();
}

void Roadmap::rebuildAdjacency() {
  std::vector<std::uint32_t> degree(nodes.size(), 0);
  for (const auto& [a, b] : edges) {
    ++degree[a];
    ++degree[b];
  }
  adj_begin.assign(nodes.size() + 1, 0);
  for (std::size_t i = 0; i < nodes.size(); ++i) adj_begin[i + 1] = adj_begin[i] + degree[i];
  adj.assign(adj_begin.back(), 0);
  adj_length_m.assign(adj_begin.back(), 0.0);
  std::vector<std::uint32_t> fill(adj_begin.begin(), adj_begin.end() - 1);
  for (const auto& [a, b] : edges) {
    const double len = (nodes[a] - nodes[b]).norm();
    adj[fill[a]] = b;
    adj_length_m[fill[a]++] = len;
    adj[fill[b]] = a;
    adj_length_m[fill[b]++] = len;
  }
}

std::size_t Roadmap::removeBlocked(const env::ClearanceMap& map, double d_safe_m) {
  std::vector<char> node_ok(nodes.size());
  for (std::size_t i = 0; i < nodes.size(); ++i) node_ok[i] = map.isFree(nodes[i], d_safe_m);
  const std::size_t before = edges.size();
  edges.erase(std::remove_if(edges.begin(), edges.end(),
                             [&](const auto& e) {
                               return !node_ok[e.first] || !node_ok[e.second] ||
                                      !map.segmentFree(nodes[e.first], nodes[e.second], d_safe_m);
                             }),
              edges.end());
  rebuildAdjacency();
  return before - edges.size();
}

Roadmap buildRoadmap(const Bounds& bounds, const env::ClearanceMap& map, double d_safe_m,
                     const RoadmapOptions& o, int threads) {
  Roadmap rm;
  Fnv1a64 obstacles;
  for (const Vec3& p : map.points()) {
    obstacles.add(p.x());
    obstacles.add(p.y());
    obstacles.add(p.z());
  }
  rm.obstacles_digest = obstacles.value();
  SeededRng rng(o.seed);
  const long max_attempts = static_cast<long>(o.samples) * o.max_sample_attempts_factor;
  rm.nodes.reserve(o.samples);
  for (long attempt = 0; attempt < max_attempts && static_cast<int>(rm.nodes.size()) < o.samples;
       ++attempt) {
    Vec3 p;
    for (int d = 0; d < 3; ++d) p[d] = rng.uniform(bounds.min_m[d], bounds.max_m[d]);
    if (map.isFree(p, d_safe_m)) rm.nodes.push_back(p);
  }
  if (rm.nodes.empty()) {
    rm.rebuildAdjacency();
    return rm;
  }
  const NodeIndex index(rm.nodes);
  const double max_len_sq = o.max_edge_length_m * o.max_edge_length_m;
  // Candidate edges (a < b) of node a; computed per node so workers never share state.
  std::vector<std::vector<std::uint32_t>> accepted(rm.nodes.size());
  auto work = [&](std::size_t first, std::size_t stride) {
    for (std::size_t a = first; a < rm.nodes.size(); a += stride) {
      for (std::uint32_t b : index.nearest(rm.nodes[a], o.k_neighbours + 1)) {
        if (b == a) continue;
        if ((rm.nodes[a] - rm.nodes[b]).squaredNorm() > max_len_sq) continue;
        if (map.segmentFree(rm.nodes[a], rm.nodes[b], d_safe_m)) accepted[a].push_back(b);
      }
    }
  };
  const std::size_t n_threads = static_cast<std::size_t>(std::max(1, threads));
  std::vector<std::thread> pool;
  for (std::size_t t = 1; t < n_threads; ++t) pool.emplace_back(work, t, n_threads);
  work(0, n_threads);
  for (auto& th : pool) th.join();
  for (std::uint32_t a = 0; a < rm.nodes.size(); ++a) {
    for (std::uint32_t b : accepted[a]) rm.edges.emplace_back(std::min(a, b), std::max(a, b));
  }
  std::sort(rm.edges.begin(), rm.edges.end());
  rm.edges.erase(std::unique(rm.edges.begin(), rm.edges.end()), rm.edges.end());
  rm.rebuildAdjacency();
  return rm;
}

}  // namespace swarm::roadmap
