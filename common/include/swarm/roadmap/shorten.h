#pragma once
/// The thesis's path shortening (Algorithm 3.1.1), generic over the test that says whether a
/// straight segment is free. TDC-JPS reconstructs its grid paths by its own paper instead
/// (grid::shortcut, farthest point in line of sight).

#include <stdexcept>
#include <string>
#include <vector>

#include "swarm/core/types.h"

namespace swarm::roadmap {

/// Options of shortenWaypoints.
struct ShortenOptions {
  /// Run only when the path has at least this many linear segments (waypoints − 1); shorter
  /// paths come back unchanged. The thesis (§3.1) runs the algorithm "only if there are more than
  /// five linear path segments", i.e. kThesisMinSegments; 0 (the default) always runs.
  int min_segments = 0;

  /// Throws std::invalid_argument naming the field when a value is out of range.
  void validate() const {
    if (min_segments < 0) {
      throw std::invalid_argument("ShortenOptions: min_segments must be >= 0 (" +
                                  std::to_string(min_segments) + ")");
    }
  }
};

/// The thesis's §3.1 rule: shorten only paths of more than five segments.
inline constexpr int kThesisMinSegments = 6;

/// Path shortening, thesis Algorithm 3.1.1, as its prose states it: "sequentially traverse
/// through the waypoints in the path and remove next waypoint if there is no obstacle between
/// the waypoint after it and the current waypoint until the last waypoint is reached". With
/// current waypoint c, next n and the one after a: when segment_free(c, a), n is removed (a
/// becomes the next); otherwise n becomes the current waypoint. The first and last waypoints
/// stay; every kept waypoint is an input waypoint, in order, and every segment of the result
/// passed segment_free (the input's own segments are taken as free).
///
/// The thesis's listing is ambiguous: its text lost lines 4, 6–11 and 13, and the surviving
/// lines ("for j = i + 2 ...: if no collision: delete waypoint(j − 1)") read literally, deleting
/// in place while j still advances, would test c against every second waypoint only. The prose
/// reading above is the one implemented. Not the TDC-JPS paper's reconstruction (§3.3, jump to
/// the farthest visible waypoint): here the search from c stops at the first blocked segment.
/// At most waypoints − 2 calls of segment_free.
///
/// segment_free(a, b) must say whether the straight segment a–b keeps the safety distance from
/// the static obstacles (the thesis ignores dynamic obstacles here).
template <class SegmentFree>
std::vector<Vec3> shortenWaypoints(const std::vector<Vec3>& waypoints, SegmentFree&& segment_free,
                                   const ShortenOptions& options = {}) {
  options.validate();
  const std::size_t segments = waypoints.empty() ? 0 : waypoints.size() - 1;
  if (waypoints.size() <= 2 || segments < static_cast<std::size_t>(options.min_segments)) {
    return waypoints;
  }
  std::vector<Vec3> out{waypoints.front()};
  std::size_t current = 0;
  std::size_t next = 1;
  while (next + 1 < waypoints.size()) {
    if (!segment_free(waypoints[current], waypoints[next + 1])) {
      out.push_back(waypoints[next]);
      current = next;
    }
    ++next;
  }
  out.push_back(waypoints.back());
  return out;
}

}  // namespace swarm::roadmap
