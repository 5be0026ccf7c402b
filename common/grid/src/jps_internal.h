#pragma once
/// JPS with a successor filter, the hook TDC-JPS uses for its target-direction cone.

#include <cstdint>
#include <functional>

#include "swarm/grid/search.h"

namespace swarm::grid::detail {

/// Given an expanded node (padded index and voxel) and its successor directions (bit mask),
/// returns the directions to keep.
using SuccessorFilter = std::function<std::uint32_t(std::size_t, const Voxel&, std::uint32_t)>;

/// jps() with successors passed through `filter` (no filter: plain JPS). Dropped successors
/// are deferred, not lost: when the open list runs dry, every node that lost some is re-opened
/// and expanded unfiltered (SearchResult::used_deferred), so the search stays complete. A
/// filter gives up optimality.
SearchResult jpsFiltered(const OccupancyGrid& grid, const Voxel& start, const Voxel& goal,
                         const JpsOptions& options, const Priority& priority,
                         const SuccessorFilter& filter);

}  // namespace swarm::grid::detail
