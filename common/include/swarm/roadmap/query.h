#pragma once
/// Start/goal connection, Dijkstra over the roadmap and path shortening.

#include <vector>

#include "swarm/core/plan_status.h"
#include "swarm/roadmap/roadmap.h"
#include "swarm/roadmap/shorten.h"

namespace swarm::roadmap {

/// A region a query must keep out of: a sphere around something standing still (a vehicle
/// parked at its goal or holding, a lost vehicle's last position). A query-time constraint: the
/// roadmap, and so its digest, stay what every vehicle shares.
struct KeepOut {
  Vec3 centre_m = Vec3::Zero();
  double radius_m = 0.0;
};

/// The point of the segment a–b nearest to p.
Vec3 closestOnSegment(const Vec3& a, const Vec3& b, const Vec3& p);

/// True when the segment a–b passes closer than radius_m to a keep-out centre and closer than a
/// itself: a path may leave a region it starts in (a vehicle that stopped beside one parked, or
/// on a path it kept out of before launch, must not be walled in), never go deeper into one.
bool entersKeepOut(const Vec3& a, const Vec3& b, const KeepOut& keep_out);
/// True when the segment a–b enters one of the regions (as above).
bool entersKeepOut(const Vec3& a, const Vec3& b, const std::vector<KeepOut>& keep_out);

/// Options of a query.
struct QueryOptions {
  std::size_t connect_candidates = 16;  ///< nearest nodes tried when connecting start and goal
  /// Regions no node or segment of the path may enter (empty: none).
  std::vector<KeepOut> keep_out;
};

/// Result of a query: a status and, when ok, the waypoints from start to goal.
struct QueryResult {
  PlanStatus status = PlanStatus::kNoPath;
  std::vector<Vec3> waypoints;          ///< start, roadmap nodes..., goal
  std::vector<std::uint32_t> node_ids;  ///< the roadmap nodes used, in order
  std::size_t nodes_expanded = 0;
};

/// Connects start and goal to every visible node among their nearest candidates and runs
/// Dijkstra (the thesis's search, §2.4; binary heap, lazy deletion) for the shortest path, skipping
/// nodes and edges that enter a keep-out region.
QueryResult queryPath(const Roadmap& roadmap, const NodeIndex& index, const env::ClearanceMap& map,
                      double d_safe_m, const Vec3& start, const Vec3& goal,
                      const QueryOptions& options = {});

/// Path shortening (thesis Algorithm 3.1.1, shortenWaypoints) with the clearance map's segment
/// check at d_safe_m plus the keep-out regions as the segment-free test. Keeps the first and last
/// waypoint; options.min_segments carries the thesis's "more than five segments" rule.
std::vector<Vec3> shortenPath(const std::vector<Vec3>& waypoints, const env::ClearanceMap& map,
                              double d_safe_m, const std::vector<KeepOut>& keep_out = {},
                              const ShortenOptions& options = {});

}  // namespace swarm::roadmap
