#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "swarm/maps/maps.h"

namespace swarm::maps {

CellGrid::CellGrid(const Bounds& region, double cell_m, const Vec3& lattice_origin_m, bool blocked,
                   const std::string& name, std::size_t max_cells)
    : cell_m_(cell_m) {
  if (!(cell_m > 0.0) || !std::isfinite(cell_m)) {
    throw MapError(name + ": cell size must be positive and finite (" + std::to_string(cell_m) +
                   ")");
  }
  double cells = 1.0;
  Vec3 first;
  for (int a = 0; a < 3; ++a) {
    first[a] = std::floor((region.min_m[a] - lattice_origin_m[a]) / cell_m);
    const double last = std::ceil((region.max_m[a] - lattice_origin_m[a]) / cell_m);
    const double n = std::max(1.0, last - first[a]);
    cells *= n;
    if (!(cells <= static_cast<double>(max_cells))) {
      throw MapError(name + ": the planning bounds hold more than " + std::to_string(max_cells) +
                     " cells of " + std::to_string(cell_m) + " m: crop the map or coarsen it");
    }
    dims_[static_cast<std::size_t>(a)] = static_cast<int>(n);
  }
  origin_m_ = lattice_origin_m + first * cell_m;
  blocked_.assign(static_cast<std::size_t>(cells), blocked ? 1 : 0);
}

Vec3 CellGrid::centre(int i, int j, int k) const {
  return origin_m_ + Vec3(i + 0.5, j + 0.5, k + 0.5) * cell_m_;
}

void CellGrid::fill(const Vec3& lo_m, const Vec3& hi_m, bool blocked) {
  std::array<int, 3> lo{}, hi{};
  for (int a = 0; a < 3; ++a) {
    const auto u = static_cast<std::size_t>(a);
    // Cells whose centre c satisfies lo <= c <= hi: index i has centre origin + (i + 0.5)·cell.
    const double l = std::ceil((lo_m[a] - origin_m_[a]) / cell_m_ - 0.5);
    const double h = std::floor((hi_m[a] - origin_m_[a]) / cell_m_ - 0.5);
    lo[u] = static_cast<int>(std::max(0.0, l));
    hi[u] = static_cast<int>(std::min(static_cast<double>(dims_[u] - 1), h));
    if (lo[u] > hi[u]) return;
  }
  const std::uint8_t v = blocked ? 1 : 0;
  for (int k = lo[2]; k <= hi[2]; ++k) {
    for (int j = lo[1]; j <= hi[1]; ++j) {
      std::fill_n(blocked_.begin() + static_cast<std::ptrdiff_t>(index(lo[0], j, k)),
                  hi[0] - lo[0] + 1, v);
    }
  }
}

void CellGrid::freeOutside(const Bounds& keep) {
  for (int k = 0; k < dims_[2]; ++k) {
    for (int j = 0; j < dims_[1]; ++j) {
      for (int i = 0; i < dims_[0]; ++i) {
        if (!keep.contains(centre(i, j, k))) blocked_[index(i, j, k)] = 0;
      }
    }
  }
}

bool CellGrid::blockedAt(const Vec3& p) const {
  std::array<int, 3> c{};
  for (int a = 0; a < 3; ++a) {
    const double f = std::floor((p[a] - origin_m_[a]) / cell_m_);
    if (!(f >= 0.0) || f >= dims_[static_cast<std::size_t>(a)]) return false;
    c[static_cast<std::size_t>(a)] = static_cast<int>(f);
  }
  return blocked_[index(c[0], c[1], c[2])] != 0;
}

std::size_t CellGrid::blockedCount() const {
  return static_cast<std::size_t>(std::count(blocked_.begin(), blocked_.end(), 1));
}

int CellGrid::interiorStride(double reach_m) const {
  const double per_cell = cell_m_ * std::sqrt(3.0);
  const double stride = std::ceil(reach_m / per_cell) - 1.0;
  if (!(stride >= 1.0)) return 1;  // also NaN
  return static_cast<int>(std::min(stride, 1e6));
}

std::vector<Vec3> CellGrid::obstaclePoints(double reach_m) const {
  // Soundness (docs/maps.md): a free point's nearest blocked point q lies on a face shared with
  // a free cell, so q's cell is a boundary cell whose centre is within cell·√3/2 of q. A blocked
  // point p reaches the lattice cell L below it within (stride − ½)·cell·√3; if L is free, the
  // segment to L leaves blocked space through a boundary cell, so a centre lies within
  // stride·cell·√3 < reach_m of p either way.
  const int stride = interiorStride(reach_m);
  const std::vector<std::uint8_t> interior = interiorCells();
  std::vector<Vec3> out;
  for (int k = 0; k < dims_[2]; ++k) {
    for (int j = 0; j < dims_[1]; ++j) {
      for (int i = 0; i < dims_[0]; ++i) {
        const std::size_t c = index(i, j, k);
        if (!blocked_[c]) continue;
        if (!interior[c] || (i % stride == 0 && j % stride == 0 && k % stride == 0)) {
          out.push_back(centre(i, j, k));
        }
      }
    }
  }
  return out;
}

std::vector<std::uint8_t> CellGrid::interiorCells() const {
  // The 3×3×3 minimum is separable: a minimum over x, then over y, then over z, each in one
  // pass, so a grid of N cells costs about 9N reads instead of 27N.
  const std::size_t nx = static_cast<std::size_t>(dims_[0]);
  const std::size_t ny = static_cast<std::size_t>(dims_[1]);
  const std::size_t nz = static_cast<std::size_t>(dims_[2]);
  std::vector<std::uint8_t> e(blocked_.size());
  for (std::size_t row = 0; row < ny * nz; ++row) {
    const std::uint8_t* b = blocked_.data() + row * nx;
    std::uint8_t* out = e.data() + row * nx;
    for (std::size_t i = 0; i < nx; ++i) {
      out[i] = b[i] & (i > 0 ? b[i - 1] : 1) & (i + 1 < nx ? b[i + 1] : 1);
    }
  }
  // In place along y and z: `before` holds the unmodified previous row (plane).
  const auto pass = [&e](std::size_t lines, std::size_t count, std::size_t stride_cells,
                         std::size_t span) {
    std::vector<std::uint8_t> before(span), current(span);
    for (std::size_t line = 0; line < lines; ++line) {
      std::uint8_t* base = e.data() + line * count * span;
      std::fill(before.begin(), before.end(), 1);
      for (std::size_t n = 0; n < count; ++n) {
        std::uint8_t* here = base + n * stride_cells;
        std::copy_n(here, span, current.begin());
        const std::uint8_t* next = n + 1 < count ? here + stride_cells : nullptr;
        for (std::size_t s = 0; s < span; ++s) {
          here[s] = current[s] & before[s] & (next ? next[s] : 1);
        }
        before.swap(current);
      }
    }
  };
  pass(nz, ny, nx, nx);           // y: in each plane, rows of nx cells
  pass(1, nz, nx * ny, nx * ny);  // z: planes of nx·ny cells
  return e;
}

std::string readMapFile(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw MapError(path + ": map file does not exist");
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw MapError(path + ": not a regular map file");
  }
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec) throw MapError(path + ": cannot read the map file's size");
  if (size > kMaxMapFileBytes) {
    throw MapError(path + ": map file larger than 256 MiB (" + std::to_string(size) + " bytes)");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw MapError(path + ": cannot open the map file");
  std::stringstream buf;
  buf << in.rdbuf();
  return buf.str();
}

}  // namespace swarm::maps
