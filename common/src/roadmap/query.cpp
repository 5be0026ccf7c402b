#include "swarm/roadmap/query.h"

#include <algorithm>
#include <limits>
#include <queue>

namespace swarm::roadmap {
namespace {

/// Roadmap nodes among the nearest candidates that see p along a free segment, with distances.
std::vector<std::pair<std::uint32_t, double>> visibleNodes(const Roadmap& rm,
                                                           const NodeIndex& index,
                                                           const env::ClearanceMap& map,
                                                           double d_safe_m, const Vec3& p,
                                                           const QueryOptions& options) {
  std::vector<std::pair<std::uint32_t, double>> out;
  for (std::uint32_t n : index.nearest(p, options.connect_candidates)) {
    if (map.segmentFree(p, rm.nodes[n], d_safe_m) &&
        !entersKeepOut(p, rm.nodes[n], options.keep_out)) {
      out.emplace_back(n, (rm.nodes[n] - p).norm());
    }
  }
  return out;
}

}  // namespace

Vec3 closestOnSegment(const Vec3& a, const Vec3& b, const Vec3& p) {
  const Vec3 ab = b - a;
  const double len2 = ab.squaredNorm();
  return a + (len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0) * ab;
}

bool entersKeepOut(const Vec3& a, const Vec3& b, const KeepOut& k) {
  const double limit2 = std::min(k.radius_m * k.radius_m, (a - k.centre_m).squaredNorm());
  return (closestOnSegment(a, b, k.centre_m) - k.centre_m).squaredNorm() < limit2;
}

bool entersKeepOut(const Vec3& a, const Vec3& b, const std::vector<KeepOut>& keep_out) {
  return std::any_of(keep_out.begin(), keep_out.end(),
                     [&](const KeepOut& k) { return entersKeepOut(a, b, k); });
}

QueryResult queryPath(const Roadmap& rm, const NodeIndex& index, const env::ClearanceMap& map,
                      double d_safe_m, const Vec3& start, const Vec3& goal,
                      const QueryOptions& options) {
  QueryResult result;
  if (!map.isFree(start, d_safe_m)) {
    result.status = PlanStatus::kStartInCollision;
    return result;
  }
  if (!map.isFree(goal, d_safe_m)) {
    result.status = PlanStatus::kGoalInCollision;
    return result;
  }
  if (map.segmentFree(start, goal, d_safe_m) && !entersKeepOut(start, goal, options.keep_out)) {
    result.status = PlanStatus::kOk;
    result.waypoints = {start, goal};
    return result;
  }
  const auto sources = visibleNodes(rm, index, map, d_safe_m, start, options);
  if (sources.empty()) {
    result.status = PlanStatus::kStartNotConnectable;
    return result;
  }
  const auto targets = visibleNodes(rm, index, map, d_safe_m, goal, options);
  if (targets.empty()) {
    result.status = PlanStatus::kGoalNotConnectable;
    return result;
  }
  constexpr double kInf = std::numeric_limits<double>::infinity();
  constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
  std::vector<double> dist(rm.nodes.size(), kInf);
  std::vector<double> to_goal(rm.nodes.size(), kInf);
  std::vector<std::uint32_t> parent(rm.nodes.size(), kNone);
  for (const auto& [n, d] : targets) to_goal[n] = d;
  using Item = std::pair<double, std::uint32_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  for (const auto& [n, d] : sources) {
    if (d < dist[n]) {
      dist[n] = d;
      open.emplace(d, n);
    }
  }
  double best = kInf;
  std::uint32_t best_node = kNone;
  while (!open.empty()) {
    const auto [d, u] = open.top();
    open.pop();
    if (d > dist[u]) continue;
    if (d >= best) break;  // every remaining path is at least this long
    ++result.nodes_expanded;
    if (d + to_goal[u] < best) {
      best = d + to_goal[u];
      best_node = u;
    }
    for (std::uint32_t e = rm.adj_begin[u]; e < rm.adj_begin[u + 1]; ++e) {
      const std::uint32_t v = rm.adj[e];
      const double nd = d + rm.adj_length_m[e];
      if (nd < dist[v] && !entersKeepOut(rm.nodes[u], rm.nodes[v], options.keep_out)) {
        dist[v] = nd;
        parent[v] = u;
        open.emplace(nd, v);
      }
    }
  }
  if (best_node == kNone) {
    result.status = PlanStatus::kNoPath;
    return result;
  }
  for (std::uint32_t n = best_node; n != kNone; n = parent[n]) result.node_ids.push_back(n);
  std::reverse(result.node_ids.begin(), result.node_ids.end());
  result.waypoints.push_back(start);
  for (std::uint32_t n : result.node_ids) result.waypoints.push_back(rm.nodes[n]);
  result.waypoints.push_back(goal);
  result.status = PlanStatus::kOk;
  return result;
}

std::vector<Vec3> shortenPath(const std::vector<Vec3>& w, const env::ClearanceMap& map,
                              double d_safe_m, const std::vector<KeepOut>& keep_out,
                              const ShortenOptions& options) {
  return shortenWaypoints(
      w,
      [&](const Vec3& a, const Vec3& b) {
        return map.segmentFree(a, b, d_safe_m) && !entersKeepOut(a, b, keep_out);
      },
      options);
}

}  // namespace swarm::roadmap
