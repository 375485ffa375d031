// Uniform grid for contact search, as a sorted cell list: every particle gets a cell, particles
// are sorted by cell (stable counting sort), and cell c holds members [start[c], start[c+1]).
// Cells are at least one largest particle diameter wide, so every contact partner lies in the 27
// cells around a particle. Cell coordinates wrap modulo the grid dimensions (each >= 3, so the
// 27 neighbours are distinct cells): particles outside the nominal box, or a box too large for
// the cell budget, only alias into shared cells, which the distance test sorts out. Results are
// therefore exact for any positions, and the cost stays proportional to the particle count.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "core/hd.h"
#include "core/vec3.h"

namespace tsg {

template <class R>
struct GridGeometry {
  Vec3<R> origin{};
  R inv_cell = 1;
  std::int32_t dims[3] = {3, 3, 3};

  TSG_HD std::uint32_t cell_count() const {
    return std::uint32_t(dims[0]) * std::uint32_t(dims[1]) * std::uint32_t(dims[2]);
  }
  TSG_HD static std::int32_t wrap(std::int64_t c, std::int32_t d) {
    if (c >= 0 && c < d) return std::int32_t(c);  // the usual case: no division
    const std::int64_t m = c % d;
    return std::int32_t(m < 0 ? m + d : m);
  }
  // Wrap of a coordinate at most one cell outside [0, d).
  TSG_HD static std::int32_t wrap_near(std::int32_t c, std::int32_t d) {
    return c < 0 ? c + d : (c >= d ? c - d : c);
  }
  TSG_HD static std::int64_t axis(R x, R origin, R inv) {
    R t = std::floor((x - origin) * inv);
    t = t < R(-4.0e18) ? R(-4.0e18) : (t > R(4.0e18) ? R(4.0e18) : t);
    return std::int64_t(t);
  }
  // Wrapped cell coordinates of a point.
  TSG_HD void coords(Vec3<R> x, std::int32_t c[3]) const {
    c[0] = wrap(axis(x.x, origin.x, inv_cell), dims[0]);
    c[1] = wrap(axis(x.y, origin.y, inv_cell), dims[1]);
    c[2] = wrap(axis(x.z, origin.z, inv_cell), dims[2]);
  }
  TSG_HD std::uint32_t index(std::int32_t cx, std::int32_t cy, std::int32_t cz) const {
    return (std::uint32_t(cz) * std::uint32_t(dims[1]) + std::uint32_t(cy)) *
               std::uint32_t(dims[0]) +
           std::uint32_t(cx);
  }
  TSG_HD std::uint32_t cell_of(Vec3<R> x) const {
    std::int32_t c[3];
    coords(x, c);
    return index(c[0], c[1], c[2]);
  }
};

// A grid covering [lo, hi] with cells of edge >= `cell`, and at most about `max_cells` cells
// (dimensions are halved, never below 3, until the budget holds).
template <class R>
TSG_HD GridGeometry<R> make_grid_geometry(Vec3<R> lo, Vec3<R> hi, R cell, std::uint64_t max_cells) {
  GridGeometry<R> g;
  g.origin = lo;
  g.inv_cell = R(1) / cell;
  const R extent[3] = {hi.x - lo.x, hi.y - lo.y, hi.z - lo.z};
  std::int64_t d[3];
  for (int a = 0; a < 3; ++a) {
    const double cells = std::floor(double(extent[a]) / double(cell)) + 1.0;
    // Not finite (an overflowed extent, NaN): three cells, as for a point; the run's check of
    // the state then names the node.
    d[a] = std::int64_t(!(cells >= 3.0) ? 3.0 : (cells > 1.0e6 ? 1.0e6 : cells));
  }
  const std::uint64_t budget = max_cells > 27 ? max_cells : 27;
  while (double(d[0]) * double(d[1]) * double(d[2]) > double(budget)) {
    int largest = 0;  // the first of the largest, as std::max_element picks
    for (int a = 1; a < 3; ++a)
      if (d[a] > d[largest]) largest = a;
    d[largest] = d[largest] / 2 > 3 ? d[largest] / 2 : 3;
  }
  for (int a = 0; a < 3; ++a) g.dims[a] = std::int32_t(d[a]);
  return g;
}

// The grid of a Verlet neighbour list over particles in [lo, hi]: cells a little wider than the
// list cut-off (2 max_radius + skin), the margin covering the rounding of the cell coordinate
// at these magnitudes so that a listed pair is never two cells apart; about 8 cells per member.
template <class R>
TSG_HD GridGeometry<R> neighbour_list_grid(Vec3<R> lo, Vec3<R> hi, R max_radius, R skin,
                                           std::uint64_t members) {
  const R eps = std::numeric_limits<R>::epsilon();
  const R m[6] = {lo.x, lo.y, lo.z, hi.x, hi.y, hi.z};
  R magnitude = 0;
  for (R v : m) magnitude = std::abs(v) > magnitude ? std::abs(v) : magnitude;
  const R reach = R(2) * max_radius + skin;
  const R cell = reach * (R(1) + R(16) * eps) + R(16) * eps * magnitude;
  return make_grid_geometry<R>(lo, hi, cell, 8 * members);
}

// Calls f(first, last) for ranges of sorted members that together hold exactly the members of
// the 27 distinct cells around cell coordinates c. Cells are numbered x-fastest, so the three
// cells of a row along x are one contiguous range unless the row wraps: 9 ranges in general.
template <class R, class F>
TSG_HD void for_each_neighbour_range(const GridGeometry<R>& g, const std::uint32_t* start,
                                     const std::int32_t c[3], F&& f) {
  const std::int32_t nx = g.dims[0];
  const bool row_contiguous = c[0] >= 1 && c[0] + 1 < nx;
  for (int dz = -1; dz <= 1; ++dz) {
    const std::int32_t z = GridGeometry<R>::wrap_near(c[2] + dz, g.dims[2]);
    for (int dy = -1; dy <= 1; ++dy) {
      const std::uint32_t row = g.index(0, GridGeometry<R>::wrap_near(c[1] + dy, g.dims[1]), z);
      if (row_contiguous) {
        f(start[row + std::uint32_t(c[0] - 1)], start[row + std::uint32_t(c[0] + 2)]);
      } else {
        for (int dx = -1; dx <= 1; ++dx) {
          const std::uint32_t cell = row + std::uint32_t(GridGeometry<R>::wrap_near(c[0] + dx, nx));
          f(start[cell], start[cell + 1]);
        }
      }
    }
  }
}

// Members sorted by cell; within a cell in their original order (so every traversal order, and
// with it every floating-point sum, is the same for any thread count).
struct CellList {
  std::vector<std::uint32_t> start;   // cell count + 1
  std::vector<std::uint32_t> member;  // positions in the member list, sorted by cell
};

// Stable counting sort of members by cell (serial; linear in members + cells).
inline void sort_into_cells(std::span<const std::uint32_t> cell_of_member, std::uint32_t cell_count,
                            CellList& out) {
  out.start.assign(std::size_t(cell_count) + 1, 0);
  for (std::uint32_t c : cell_of_member) ++out.start[c + 1];
  for (std::uint32_t c = 0; c < cell_count; ++c) out.start[c + 1] += out.start[c];
  out.member.resize(cell_of_member.size());
  // Scatter with start[c] as the fill pointer of cell c; afterwards start[c] is the end of cell
  // c, i.e. the start of cell c + 1, so shifting by one restores the starts.
  for (std::uint32_t m = 0; m < cell_of_member.size(); ++m)
    out.member[out.start[cell_of_member[m]]++] = m;
  for (std::uint32_t c = cell_count; c > 0; --c) out.start[c] = out.start[c - 1];
  out.start[0] = 0;
}

}  // namespace tsg
