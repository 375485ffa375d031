// The pairs of points that may lie closer than a distance, found through a grid of cells that
// wide instead of every pair (the molecule builders: a coarse-graining of 201k atoms took 79 s
// pair by pair). Callers apply their own exact test to each candidate.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <map>
#include <vector>

#include "core/error.h"
#include "core/vec3.h"

namespace tsg {

// Calls f(i, j) for every pair i < j of points in the same or neighbouring cells of width
// `reach` (a superset of the pairs closer than `reach`), in the order of the plain double loop
// (i, then j), so that what is built from them is what the double loop built.
template <class F>
void for_each_candidate_pair(const std::vector<Vec3d>& points, double reach, F&& f) {
  require_positive("reach of the pair search", reach);
  using Cell = std::array<std::int64_t, 3>;
  const auto cell_of = [reach](Vec3d p) {
    return Cell{std::int64_t(std::floor(p.x / reach)), std::int64_t(std::floor(p.y / reach)),
                std::int64_t(std::floor(p.z / reach))};
  };
  std::map<Cell, std::vector<std::uint32_t>> cells;  // members in increasing index
  for (std::uint32_t i = 0; i < points.size(); ++i) cells[cell_of(points[i])].push_back(i);
  std::vector<std::uint32_t> near;
  for (std::uint32_t i = 0; i < points.size(); ++i) {
    const Cell c = cell_of(points[i]);
    near.clear();
    for (std::int64_t dx = -1; dx <= 1; ++dx)
      for (std::int64_t dy = -1; dy <= 1; ++dy)
        for (std::int64_t dz = -1; dz <= 1; ++dz) {
          const auto it = cells.find({c[0] + dx, c[1] + dy, c[2] + dz});
          if (it == cells.end()) continue;
          near.insert(near.end(), std::upper_bound(it->second.begin(), it->second.end(), i),
                      it->second.end());
        }
    std::sort(near.begin(), near.end());
    for (std::uint32_t j : near) f(i, j);
  }
}

}  // namespace tsg
