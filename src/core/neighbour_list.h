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

// Whether a particle that moved by `moved` since the build calls for a rebuild, `move2` being
// rebuild_move2 of the list's skin (a move that is not a number does).
template <class R>
TSG_HD bool calls_for_rebuild(Vec3<R> moved, R move2) {
  return !(dot(moved, moved) < move2);
}

// The skin that tunes itself (a backend's skin 0, the default). Which skin is fastest depends on
// the system: Brownian chains, whose particles wander freely, want a thin one (a thicker one
// lists more pairs and is rebuilt barely less often); tensegrity filaments, whose particles
// jiggle about their anchors, a thick one (mt_swarm_512: a list lives 13 cycles at skin 0.8,
// 127 at 1.6; docs/performance.md). Each list's cost per cycle of its life is counted (not
// timed, so that a system gives the same skins, and so the same lists, on any machine and
// thread count): (build_cost_per_member x members + the candidates its build tested) / its
// cycles + listed_cost x the pairs it holds (the contact step tests each every cycle). The
// tuner searches the skins a factor `step` apart, upwards from where it stands and then
// downwards from the best, each way until `patience` lists in a row cost more than the best,
// stays at the best for `settled_lists` lists, and searches again (the system may change). The
// first search waits until the lists have lived `warmup_cycles`: a system set up at rest or
// overlapping first lives through a transient whose lists say little of its skin. Nor does it
// thicken a skin whose list holds `most_listed_per_member` pairs per member (memory).
struct SkinTuner {
  static constexpr double step = 1.25, least = 0.1, most = 3.0;  // skins in diameters
  // Measured on mt_swarm_512 (docs/performance.md): the cost of a build per member (cells,
  // sort, the 27 cells' ranges) and of a listed pair per cycle, in candidate tests.
  static constexpr double build_cost_per_member = 6, listed_cost = 0.125;
  static constexpr int patience = 2;
  static constexpr unsigned settled_lists = 64;
  static constexpr double warmup_cycles = 200, most_listed_per_member = 32;
  double skin = 0.8;                       // the current list's
  double best_skin = 0.8, best_cost = -1;  // of this search (< 0: nothing measured yet)
  double lived = 0;                        // cycles, all lists together
  int direction = 0;                       // searching up (+1) or down (-1), or settled (0)
  int worse = 0;                           // lists in a row that cost more than the best
  unsigned settled = settled_lists - 1;    // lists since the last search ended

  TSG_HD void list_ended(std::uint64_t cycles, std::uint64_t members, std::uint64_t candidates,
                         std::uint64_t listed) {
    if (cycles == 0) return;  // rebuilt at once (a move between runs): says nothing of the skin
    const double cost = (build_cost_per_member * double(members) + double(candidates)) /
                            double(cycles) +
                        listed_cost * double(listed);
    lived += double(cycles);
    if (direction == 0) {
      if (lived < warmup_cycles || ++settled < settled_lists) return;
      direction = 1;  // search again, from this list's cost
      best_cost = -1;
    }
    if (best_cost < 0 || cost < best_cost) {
      best_cost = cost;
      best_skin = skin;
      worse = 0;
    } else {
      ++worse;
    }
    const double next = direction > 0 ? skin * step : skin / step;
    const bool crowded = direction > 0 && double(listed) > most_listed_per_member * double(members);
    if (worse < patience && next >= least && next <= most && !crowded) {
      skin = next;
    } else if (direction > 0 && best_skin / step >= least) {
      direction = -1;  // then downwards from the best
      worse = 0;
      skin = best_skin / step;
    } else {
      direction = 0;
      settled = 0;
      skin = best_skin;
    }
  }
};

// Whether row k (particle node i) lists sorted member s (node j) once within reach: not itself,
// not when both are fixed (neither would move), not when bonded if bonded pairs are excluded.
TSG_HD bool listed_pair(std::uint32_t k, std::uint32_t s, std::uint32_t i, std::uint32_t j,
                        const std::uint8_t* fixed, bool exclude_bonded,
                        const std::uint32_t* bond_offset, const std::uint32_t* bond_other) {
  if (s == k || (fixed[i] && fixed[j])) return false;
  return !(exclude_bonded && joined(bond_offset, bond_other, i, j));
}

// The arrays a list build reads.
template <class R>
struct ListSource {
  GridGeometry<R> grid;
  const std::uint32_t* cell_start;
  const SortedParticle<R>* sorted;
  const std::uint32_t* sorted_node;
  const std::uint8_t* fixed;
  const std::uint32_t* bond_offset;  // the springs between particles (core/adjacency.h)
  const std::uint32_t* bond_other;
  R skin;
  bool exclude_bonded;

  TSG_HD bool listed(std::uint32_t k, std::uint32_t s) const {
    return listed_pair(k, s, sorted_node[k], sorted_node[s], fixed, exclude_bonded, bond_offset,
                       bond_other);
  }
};

// Calls f(node, sum of radii) for each neighbour row k lists, in cell order; returns how many
// candidates (members of the 27 cells) it tested.
template <class R, class F>
TSG_HD std::uint32_t for_each_listed(const ListSource<R>& src, std::uint32_t k, F&& f) {
  const SortedParticle<R> p = src.sorted[k];
  std::int32_t c[3];
  src.grid.coords(p.x, c);
  std::uint32_t tested = 0;
  for_each_neighbour_range(src.grid, src.cell_start, c,
                           [&](std::uint32_t first, std::uint32_t last) {
                             tested += last - first;
                             for (std::uint32_t s = first; s < last; ++s) {
                               const SortedParticle<R> q = src.sorted[s];
                               if (within_reach(p.x, p.r, q.x, q.r, src.skin) && src.listed(k, s))
                                 f(src.sorted_node[s], p.r + q.r);
                             }
                           });
  return tested;
}

}  // namespace tsg
