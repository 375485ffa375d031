// The rules of the Verlet neighbour list, written once for the backends that build one (cpu,
// cuda): which particles of the 27 cells around a particle (core/cell_grid.h) its row lists, in
// what order.
#pragma once

#include <cstdint>

#include "core/adjacency.h"
#include "core/cell_grid.h"
#include "core/hd.h"
#include "core/vec3.h"

namespace tsg {

// A particle as the list build sees it: its position at the build and its radius.
template <class R>
struct SortedParticle {
  Vec3<R> x;
  R r;
};

// Whether q is within reach of p: closer than the sum of radii plus the skin. A distance that
// is not a number is within reach, so that a bad position reaches the contacts.
template <class R>
TSG_HD bool within_reach(Vec3<R> px, R pr, Vec3<R> qx, R qr, R skin) {
  const Vec3<R> d = px - qx;
  const R cutoff = pr + qr + skin;
  return !(dot(d, d) >= cutoff * cutoff);
}

// The list stays complete while no particle has moved more than skin / 2 since its build; it is
// rebuilt once one has moved 0.45 skin, which leaves a margin for rounding. The squared move
// that calls for a rebuild:
template <class R>
TSG_HD R rebuild_move2(R skin) {
  const R trigger = R(0.45) * skin;
  return trigger * trigger;
}

// Whether a particle that moved by `moved` since the build calls for a rebuild (a move that is
// not a number does).
template <class R>
TSG_HD bool calls_for_rebuild(Vec3<R> moved, R skin) {
  return !(dot(moved, moved) < rebuild_move2(skin));
}

// Whether row k (particle node i) lists sorted member s (node j) once within reach: not itself,
// not when both are fixed (neither would move), not when bonded if bonded pairs are excluded.
TSG_HD bool listed_pair(std::uint32_t k, std::uint32_t s, std::uint32_t i, std::uint32_t j,
                        const std::uint8_t* fixed, bool exclude_bonded,
                        const std::uint32_t* spring_offset, const std::uint32_t* spring_other) {
  if (s == k || (fixed[i] && fixed[j])) return false;
  return !(exclude_bonded && joined(spring_offset, spring_other, i, j));
}

// The arrays a list build reads.
template <class R>
struct ListSource {
  GridGeometry<R> grid;
  const std::uint32_t* cell_start;
  const SortedParticle<R>* sorted;
  const std::uint32_t* sorted_node;
  const std::uint8_t* fixed;
  const std::uint32_t* spring_offset;
  const std::uint32_t* spring_other;
  R skin;
  bool exclude_bonded;

  TSG_HD bool listed(std::uint32_t k, std::uint32_t s) const {
    return listed_pair(k, s, sorted_node[k], sorted_node[s], fixed, exclude_bonded, spring_offset,
                       spring_other);
  }
};

// Calls f(node, sum of radii) for each neighbour row k lists, in cell order.
template <class R, class F>
TSG_HD void for_each_listed(const ListSource<R>& src, std::uint32_t k, F&& f) {
  const SortedParticle<R> p = src.sorted[k];
  std::int32_t c[3];
  src.grid.coords(p.x, c);
  for_each_neighbour_range(src.grid, src.cell_start, c,
                           [&](std::uint32_t first, std::uint32_t last) {
                             for (std::uint32_t s = first; s < last; ++s) {
                               const SortedParticle<R> q = src.sorted[s];
                               if (within_reach(p.x, p.r, q.x, q.r, src.skin) && src.listed(k, s))
                                 f(src.sorted_node[s], p.r + q.r);
                             }
                           });
}

}  // namespace tsg
