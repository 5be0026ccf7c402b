#include "swarm/grid/search.h"

#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <unordered_set>
#include <utility>

#include "best_first.h"
#include "jps_internal.h"
#include "node_table.h"
#include "option_error.h"

namespace swarm::grid {
namespace {

constexpr double kTieTolerance = 1e-9;  // path costs closer than this count as equal

/// Sign of an integer: -1, 0 or 1.
int sign(int v) { return (v > 0) - (v < 0); }

/// Bit of the 27-bit neighbourhood mask for an offset in {-1, 0, 1}³.
std::uint32_t cellBit(int x, int y, int z) {
  if (std::abs(x) > 1 || std::abs(y) > 1 || std::abs(z) > 1) {
    throw std::logic_error("jps tables: detour leaves the 3x3x3 block");
  }
  return 1u << static_cast<unsigned>((x + 1) + 3 * (y + 1) + 9 * (z + 1));
}

/// Mask of the cells a move from (x, y, z) by dir occupies (its bounding box), relative to the
/// centre of the block.
std::uint32_t moveCells(int x, int y, int z, const Direction& d) {
  std::uint32_t m = 0;
  for (int bz = std::min(0, d.dz); bz <= std::max(0, d.dz); ++bz) {
    for (int by = std::min(0, d.dy); by <= std::max(0, d.dy); ++by) {
      for (int bx = std::min(0, d.dx); bx <= std::max(0, d.dx); ++bx) {
        m |= cellBit(x + bx, y + by, z + bz);
      }
    }
  }
  return m;
}

/// Pruning tables of 3D JPS, derived once from the move model.
struct JpsTables {
  /// Canonical successors S(d): d and every move that keeps a non-empty subset of d's axes.
  std::array<std::uint32_t, kDirectionCount> canonical{};
  /// S(d) \ {d}, planar before axial, for the recursive scans of a diagonal jump.
  std::array<std::vector<int>, kDirectionCount> sub{};
  /// For each e outside S(d): the cells of the detour from the parent x−d to x+e that makes
  /// x→x+e unnecessary. The detour is the octile path when it is strictly cheaper than
  /// d then e, or e then d when d ∈ S(e) (equal cost, more diagonal move first).
  std::array<std::vector<std::pair<int, std::uint32_t>>, kDirectionCount> detour{};
};

JpsTables buildJpsTables() {
  JpsTables t;
  const auto& dirs = directions();
  auto isSub = [](const Direction& c, const Direction& d) {
    return (c.dx == 0 || c.dx == d.dx) && (c.dy == 0 || c.dy == d.dy) &&
           (c.dz == 0 || c.dz == d.dz);
  };
  for (std::size_t di = 0; di < dirs.size(); ++di) {
    const Direction& d = dirs[di];
    for (int axes = 2; axes >= 1; --axes) {
      for (std::size_t ci = 0; ci < dirs.size(); ++ci) {
        if (ci != di && dirs[ci].axes == axes && isSub(dirs[ci], d)) {
          t.sub[di].push_back(static_cast<int>(ci));
        }
      }
    }
    t.canonical[di] = 1u << di;
    for (int c : t.sub[di]) t.canonical[di] |= 1u << static_cast<unsigned>(c);
    for (std::size_t ei = 0; ei < dirs.size(); ++ei) {
      if ((t.canonical[di] >> ei) & 1u) continue;
      const Direction& e = dirs[ei];
      const int sx = d.dx + e.dx, sy = d.dy + e.dy, sz = d.dz + e.dz;
      const double via_x = d.cost + e.cost;
      std::uint32_t cells = 0;
      if (octileDistance(sx, sy, sz) < via_x - kTieTolerance) {
        // Greedy sign moves from the parent trace an octile (shortest free-space) path.
        int x = -d.dx, y = -d.dy, z = -d.dz;
        while (x != e.dx || y != e.dy || z != e.dz) {
          const int mi = directionIndex(sign(e.dx - x), sign(e.dy - y), sign(e.dz - z));
          const Direction& m = dirs[static_cast<std::size_t>(mi)];
          cells |= moveCells(x, y, z, m);
          x += m.dx;
          y += m.dy;
          z += m.dz;
        }
      } else if (isSub(d, e)) {
        cells =
            moveCells(-d.dx, -d.dy, -d.dz, e) | moveCells(e.dx - d.dx, e.dy - d.dy, e.dz - d.dz, d);
      } else {
        throw std::logic_error("jps tables: non-canonical pair without a detour");
      }
      t.detour[di].emplace_back(static_cast<int>(ei), cells);
    }
  }
  return t;
}

const JpsTables& jpsTables() {
  static const JpsTables kTables = buildJpsTables();
  return kTables;
}

/// One JPS query; holds the per-search state.
class JpsSearch {
 public:
  JpsSearch(const OccupancyGrid& grid, const Voxel& goal, const JpsOptions& options)
      : grid_(grid),
        tables_(jpsTables()),
        footprint_(moveFootprints()),
        dirs_(directions()),
        goal_(grid.index(goal)),
        max_steps_{options.max_jump_steps, options.max_planar_jump_steps,
                   options.max_volumetric_jump_steps} {
    for (std::size_t d = 0; d < off_.size(); ++d) {
      off_[d] = grid.offset(dirs_[d].dx, dirs_[d].dy, dirs_[d].dz);
    }
  }

  /// Forced successors of a node reached by dir whose neighbourhood mask is `mask`.
  std::uint32_t forced(std::uint32_t mask, std::size_t dir) const {
    std::uint32_t f = 0;
    if (mask == 0) return f;
    for (const auto& [e, cells] : tables_.detour[dir]) {
      if ((mask & cells) != 0 && (mask & footprint_[static_cast<std::size_t>(e)]) == 0) {
        f |= 1u << static_cast<unsigned>(e);
      }
    }
    return f;
  }

  /// Walks from `from` (neighbourhood mask `mask`) along dir until a jump point: the goal, a
  /// node with a forced successor, a node whose sub-move scans find one, or the step bound.
  /// Returns true with its index and number of moves.
  bool jump(std::size_t from, std::uint32_t mask, std::size_t dir, std::size_t* out, int* steps) {
    std::size_t cur = from;
    for (int k = 1;; ++k) {
      if ((mask & footprint_[dir]) != 0) return false;
      cur = static_cast<std::size_t>(static_cast<std::ptrdiff_t>(cur) + off_[dir]);
      *out = cur;
      *steps = k;
      if (cur == goal_ || k >= max_steps_[static_cast<std::size_t>(dirs_[dir].axes - 1)]) {
        return true;
      }
      mask = grid_.neighbourhoodMask(cur);
      if (forced(mask, dir) != 0) return true;
      for (int s : tables_.sub[dir]) {
        std::size_t o = 0;
        int st = 0;
        if (jump(cur, mask, static_cast<std::size_t>(s), &o, &st)) {
          *out = cur;
          *steps = k;
          return true;
        }
      }
    }
  }

  const JpsTables& tables() const { return tables_; }
  const std::array<Direction, kDirectionCount>& dirs() const { return dirs_; }
  const std::array<std::uint32_t, kDirectionCount>& footprint() const { return footprint_; }

 private:
  const OccupancyGrid& grid_;
  const JpsTables& tables_;
  const std::array<std::uint32_t, kDirectionCount>& footprint_;
  const std::array<Direction, kDirectionCount>& dirs_;
  std::array<std::ptrdiff_t, kDirectionCount> off_{};
  std::size_t goal_;
  std::array<int, 3> max_steps_;  // by number of axes of the move
};

}  // namespace

void Priority::validate() const {
  auto bad = [](const std::string& field, double v) {
    detail::badOption("Priority", field, v, field == "horizon" ? "positive" : "non-negative");
  };
  if (!(g_weight >= 0.0)) bad("g_weight", g_weight);
  if (!(h_weight >= 0.0)) bad("h_weight", h_weight);
  if (!(a0 >= 0.0)) bad("a0", a0);
  if (!(b0 >= 0.0)) bad("b0", b0);
  if (!(horizon > 0.0)) bad("horizon", horizon);
}

double Priority::operator()(double g, double h) const {
  if (kind == Kind::kLinear) return g_weight * g + h_weight * h;
  const double r = std::clamp(h / horizon, 0.0, 1.0);
  return std::pow(a0, 1.0 - r) * g + std::pow(b0, r) * h;
}

void JpsOptions::validate() const {
  auto check = [](const char* field, int v) {
    if (v < 1) {
      throw std::invalid_argument(std::string("JpsOptions: ") + field + " must be at least 1 (" +
                                  std::to_string(v) + ")");
    }
  };
  check("max_jump_steps", max_jump_steps);
  check("max_planar_jump_steps", max_planar_jump_steps);
  check("max_volumetric_jump_steps", max_volumetric_jump_steps);
}

SearchResult astar(const OccupancyGrid& grid, const Voxel& start, const Voxel& goal,
                   const Priority& priority) {
  priority.validate();
  const auto& dirs = directions();
  return detail::bestFirst(grid, start, goal, priority, 1.0, [&dirs](std::size_t, int d) {
    return dirs[static_cast<std::size_t>(d)].cost;
  });
}

SearchResult jps(const OccupancyGrid& grid, const Voxel& start, const Voxel& goal,
                 const JpsOptions& options, const Priority& priority) {
  return detail::jpsFiltered(grid, start, goal, options, priority, {});
}

SearchResult detail::jpsFiltered(const OccupancyGrid& grid, const Voxel& start, const Voxel& goal,
                                 const JpsOptions& options, const Priority& priority_in,
                                 const SuccessorFilter& filter) {
  options.validate();
  priority_in.validate();
  SearchResult result;
  result.status = detail::checkEndpoints(grid, start, goal);
  if (result.status != PlanStatus::kOk) return result;
  result.status = PlanStatus::kNoPath;
  detail::checkAddressable(grid);
  Priority priority = priority_in;
  if (priority.kind == Priority::Kind::kAdaptive) {
    priority.horizon = std::max(1e-9, euclideanDistance(start, goal));
  }
  const bool reopen = priority.admissible();
  JpsSearch search(grid, goal, options);
  const auto& dirs = search.dirs();
  const auto& tables = search.tables();
  constexpr std::uint32_t kAllDirections = (1u << kDirectionCount) - 1;
  constexpr std::uint32_t kStartMark = 1u << kDirectionCount;  // arrival bit of the start

  detail::NodeTable nodes(grid.cellCount());
  std::vector<detail::OpenEntry> open_storage;
  open_storage.reserve(detail::kOpenReserve);
  std::priority_queue<detail::OpenEntry, std::vector<detail::OpenEntry>, detail::OpenOrder> open(
      detail::OpenOrder{}, std::move(open_storage));
  const auto s = static_cast<std::uint32_t>(grid.index(start));
  const auto t = static_cast<std::uint32_t>(grid.index(goal));
  nodes.at(s).g = 0.0;
  nodes.at(s).arrival = kStartMark;
  open.push({priority(0.0, octileDistance(start, goal)), 0.0, s, 0});
  // Nodes whose successors the filter dropped: re-opened, unfiltered, if the open list runs dry.
  std::vector<std::uint32_t> deferred;
  std::unordered_set<std::uint32_t> unfiltered;
  while (!open.empty() || !deferred.empty()) {
    if (open.empty()) {
      for (const std::uint32_t idx : deferred) {
        unfiltered.insert(idx);
        open.push({priority(nodes.at(idx).g, octileDistance(grid.voxelOf(idx), goal)),
                   nodes.at(idx).g, idx, 0});
      }
      deferred.clear();
      result.used_deferred = true;
      continue;
    }
    const detail::OpenEntry e = open.top();
    open.pop();
    detail::SearchNode& n = nodes.at(e.idx);
    if (e.g > n.g + kTieTolerance) continue;
    if (e.idx == t) {
      result.status = PlanStatus::kOk;
      result.cost = n.g;
      result.path = detail::reconstruct(grid, nodes, t);
      return result;
    }
    const std::uint32_t mask = grid.neighbourhoodMask(e.idx);
    std::uint32_t successors = 0;
    if ((n.arrival & kStartMark) != 0) successors = kAllDirections;
    for (std::size_t d = 0; d < dirs.size(); ++d) {
      if ((n.arrival >> d) & 1u) successors |= tables.canonical[d] | search.forced(mask, d);
    }
    successors &= legalMoves(mask) & ~n.expanded;
    if (successors == 0) continue;
    const Voxel v = grid.voxelOf(e.idx);
    if (filter && unfiltered.count(e.idx) == 0) {
      const std::uint32_t kept = filter(e.idx, v, successors);
      if ((successors & ~kept) != 0) deferred.push_back(e.idx);
      successors &= kept;
      if (successors == 0) continue;
    }
    n.expanded |= successors;
    ++result.expansions;
    const double g0 = n.g;
    for (std::size_t d = 0; d < dirs.size(); ++d) {
      if (((successors >> d) & 1u) == 0) continue;
      std::size_t j = 0;
      int steps = 0;
      if (!search.jump(e.idx, mask, d, &j, &steps)) continue;
      const double g = g0 + steps * dirs[d].cost;
      detail::SearchNode& m = nodes.at(j);
      const std::uint32_t bit = 1u << d;
      if (g < m.g - kTieTolerance) {
        if (m.expanded != 0 && !reopen) continue;
        m.g = g;
        m.parent = e.idx;
        m.arrival = bit;
        m.expanded = 0;
      } else if (g <= m.g + kTieTolerance && (m.arrival & bit) == 0) {
        m.arrival |= bit;  // an equally short arrival may need other successors
      } else {
        continue;
      }
      const Voxel w{v.x + steps * dirs[d].dx, v.y + steps * dirs[d].dy, v.z + steps * dirs[d].dz};
      open.push({priority(m.g, octileDistance(w, goal)), m.g, static_cast<std::uint32_t>(j),
                 static_cast<std::uint32_t>(d)});
    }
  }
  return result;
}

std::vector<Voxel> expandPath(const std::vector<Voxel>& path) {
  std::vector<Voxel> out;
  if (path.empty()) return out;
  out.push_back(path.front());
  for (std::size_t i = 1; i < path.size(); ++i) {
    Voxel c = path[i - 1];
    const Voxel& b = path[i];
    while (c != b) {
      c = Voxel{c.x + sign(b.x - c.x), c.y + sign(b.y - c.y), c.z + sign(b.z - c.z)};
      out.push_back(c);
    }
  }
  return out;
}

std::vector<Voxel> turningPoints(const std::vector<Voxel>& path) {
  const std::vector<Voxel> full = expandPath(path);
  std::vector<Voxel> out;
  for (std::size_t i = 0; i < full.size(); ++i) {
    if (i == 0 || i + 1 == full.size()) {
      out.push_back(full[i]);
      continue;
    }
    const Voxel& a = full[i - 1];
    const Voxel& b = full[i];
    const Voxel& c = full[i + 1];
    if (b.x - a.x != c.x - b.x || b.y - a.y != c.y - b.y || b.z - a.z != c.z - b.z) {
      out.push_back(b);
    }
  }
  return out;
}

double pathCost(const OccupancyGrid& grid, const std::vector<Voxel>& path) {
  const std::vector<Voxel> full = expandPath(path);
  if (full.empty() || grid.blocked(full.front())) return -1.0;
  const auto& dirs = directions();
  double cost = 0.0;
  for (std::size_t i = 1; i < full.size(); ++i) {
    const Voxel& a = full[i - 1];
    const Voxel& b = full[i];
    const int d = directionIndex(b.x - a.x, b.y - a.y, b.z - a.z);
    if (d < 0 || !moveLegal(grid.neighbourhoodMask(grid.index(a)), d)) return -1.0;
    cost += dirs[static_cast<std::size_t>(d)].cost;
  }
  return cost;
}

}  // namespace swarm::grid
