// The bodies of one cycle (cycle.h): one functor per step, called once per index by a kernel
// launch on the device (cuda.cu), by OpenMP's threads on the host (the cpu backend, cpu.cpp)
// or by a serial loop (tests/backends/cuda_host_device.h). All physics comes from
// core/physics.h, the list's rules from core/neighbour_list.h, the grid from core/cell_grid.h.
//
// Every body first asks `active()`: the cycle is recorded once (a CUDA graph) and replayed, so
// the steps that run only sometimes (the neighbour-list build, every step after a bad node) are
// switched by flags in device memory instead of by the host.
#pragma once

#include <cstdint>
#include <limits>

#include "backends/cuda/atomics.h"
#include "backends/cuda/cycle_data.h"
#include "core/adjacency.h"
#include "core/cell_grid.h"
#include "core/hd.h"
#include "core/neighbour_list.h"
#include "core/physics.h"

namespace tsg::cuda {

// Marks the neighbour list for a rebuild when particle i, now at x, calls for one.
template <class R>
TSG_HD void check_moved(const CycleData<R>& d, std::uint32_t i, Vec3<R> x) {
  if (calls_for_rebuild(x - d.x_build[i], d.build->move2)) atomic_set(&d.build->rebuild);
}

// Where entry e of neighbour row k is stored: entry-major (a warp's rows side by side), or,
// where a host's executor stores the rows one after another, from the row's start.
template <class R>
TSG_HD std::size_t row_at(const CycleData<R>& d, std::uint32_t k, std::uint32_t e) {
  return d.row_start ? std::size_t(d.row_start[k]) + e : std::size_t(e) * d.members + k;
}

template <class R>
struct RunningBody {
  CycleData<R> d;
  TSG_HD bool active() const { return !d.run->stopped; }
};
template <class R>
struct BuildingBody {
  CycleData<R> d;
  TSG_HD bool active() const { return d.build->building != 0; }
};

// Decides whether this cycle rebuilds the neighbour list, resets the bounds and, where the skin
// tunes itself, gives the new list its skin from the life of the one that ends.
template <class R>
struct BeginBuild : RunningBody<R> {
  TSG_HD void operator()(std::uint32_t) const {
    BuildState<R>& b = *this->d.build;
    RunCounters& run = *this->d.run;
    b.building = (b.rebuild || run.force_rebuild) ? 1 : 0;
    if (!b.building) return;
    b.rebuild = 0;
    run.force_rebuild = 0;
    ++run.builds;
    if (b.tunes) {
      if (b.lists > 0)
        b.tuner.list_ended(run.cycle - b.built_at, this->d.members, b.candidates, b.listed);
      b.skin = R(b.tuner.skin);
      b.move2 = rebuild_move2(b.skin);
    }
    b.built_at = run.cycle;
    b.candidates = b.listed = 0;
    ++b.lists;
    for (int a = 0; a < 3; ++a) {
      b.lo[a] = ordered_key(std::numeric_limits<R>::max());
      b.hi[a] = ordered_key(std::numeric_limits<R>::lowest());
    }
  }
};

// Position of member m, for the bounds reduction.
template <class R>
struct MemberPosition : BuildingBody<R> {
  int parity = 0;
  TSG_HD Vec3<R> operator()(std::uint32_t m) const {
    return this->d.x[parity][this->d.particles[m]];
  }
};

// Folds one point into the bounds (the reduction's last step, or the host's whole loop).
template <class R>
TSG_HD void add_to_bounds(BuildState<R>& b, Vec3<R> p) {
  const R c[3] = {p.x, p.y, p.z};
  for (int a = 0; a < 3; ++a) {
    const auto k = ordered_key(c[a]);
    b.lo[a] = k < b.lo[a] ? k : b.lo[a];
    b.hi[a] = k > b.hi[a] ? k : b.hi[a];
  }
}

template <class R>
struct PlanGrid : BuildingBody<R> {
  TSG_HD void operator()(std::uint32_t) const {
    BuildState<R>& b = *this->d.build;
    const Vec3<R> lo{from_ordered_key<R>(b.lo[0]), from_ordered_key<R>(b.lo[1]),
                     from_ordered_key<R>(b.lo[2])};
    const Vec3<R> hi{from_ordered_key<R>(b.hi[0]), from_ordered_key<R>(b.hi[1]),
                     from_ordered_key<R>(b.hi[2])};
    b.grid = neighbour_list_grid<R>(lo, hi, this->d.max_radius, b.skin, this->d.members);
    b.excludes_bonded = this->d.params->exclude_bonded;
  }
};

// Cell c (of cell_capacity + 1): count and fill pointer to zero, for the cells of this build's
// grid and the end of the last (what lies beyond is scanned but never read).
template <class R>
struct ClearCells : BuildingBody<R> {
  TSG_HD void operator()(std::uint32_t c) const {
    const std::uint32_t cells = this->d.build->grid.cell_count();
    if (c > cells) return;
    this->d.cell_start[c] = 0;
    if (c < cells) this->d.cell_fill[c] = 0;
  }
};

template <class R>
struct CountCells : BuildingBody<R> {
  int parity = 0;
  TSG_HD void operator()(std::uint32_t m) const {
    const std::uint32_t c = this->d.build->grid.cell_of(this->d.x[parity][this->d.particles[m]]);
    this->d.member_cell[m] = c;
    atomic_add(&this->d.cell_start[c], 1u);
  }
};

// After the exclusive scan of the counts: member m into a free slot of its cell.
template <class R>
struct ScatterMembers : BuildingBody<R> {
  TSG_HD void operator()(std::uint32_t m) const {
    const std::uint32_t c = this->d.member_cell[m];
    this->d.sorted_member[this->d.cell_start[c] + atomic_add(&this->d.cell_fill[c], 1u)] = m;
  }
};

// The scatter fills a cell in arrival order; sorting each cell by member restores the order of
// the stable counting sort (core/cell_grid.h), so the list does not depend on thread timing.
template <class R>
struct SortCell : BuildingBody<R> {
  TSG_HD void operator()(std::uint32_t c) const {
    if (c >= this->d.build->grid.cell_count()) return;
    std::uint32_t* m = this->d.sorted_member;
    for (std::uint32_t k = this->d.cell_start[c] + 1; k < this->d.cell_start[c + 1]; ++k) {
      const std::uint32_t key = m[k];
      std::uint32_t j = k;
      for (; j > this->d.cell_start[c] && m[j - 1] > key; --j) m[j] = m[j - 1];
      m[j] = key;
    }
  }
};

template <class R>
struct GatherSorted : BuildingBody<R> {
  int parity = 0;
  TSG_HD void operator()(std::uint32_t k) const {
    const std::uint32_t node = this->d.particles[this->d.sorted_member[k]];
    const Vec3<R> x = this->d.x[parity][node];
    this->d.sorted_node[k] = node;
    this->d.sorted[k] = {x, this->d.radius[node]};
    this->d.x_build[node] = x;
  }
};

// The neighbour list's rules (core/neighbour_list.h) over this state at the last build.
template <class R>
TSG_HD ListSource<R> list_source(const CycleData<R>& d) {
  const BuildState<R>& b = *d.build;
  return {b.grid,        d.cell_start, d.sorted, d.sorted_node,         d.fixed,
          d.bond_offset, d.bond_other, b.skin,   b.excludes_bonded != 0};
}

// Row k of the neighbour list: its first row_capacity entries and its full length; a build's
// rows count the candidates they tested and the pairs they hold (for the skin's tuning).
template <class R>
struct ListRow {
  CycleData<R> d;
  bool always = false;  // a refill after the capacity grew, outside any build
  TSG_HD bool active() const { return always || d.build->building != 0; }
  TSG_HD void operator()(std::uint32_t k) const {
    std::uint32_t count = 0;
    const std::uint32_t tested = for_each_listed(list_source(d), k,
                                                 [&](std::uint32_t node, R touch) {
                                                   if (count < d.row_capacity) {
                                                     d.row_node[row_at(d, k, count)] = node;
                                                     d.row_touch[row_at(d, k, count)] = touch;
                                                   }
                                                   ++count;
                                                 });
    d.row_count[k] = count;
    if (count > d.row_capacity) atomic_max(&d.run->max_row, count);
    if (!always) {
      warp_add(&d.build->candidates, tested);
      warp_add(&d.build->listed, count);
    }
  }
};

template <class R>
struct EndBuild : BuildingBody<R> {
  TSG_HD void operator()(std::uint32_t) const { this->d.build->building = 0; }
};

// Contact force on the particle of row k from its listed neighbours, summed in list order.
template <class R>
struct Contacts : RunningBody<R> {
  int parity = 0;
  struct Sum {
    Vec3<R> f{};
    std::uint32_t touching = 0, capped = 0;  // pairs, each counted at its lower node
  };
  TSG_HD void operator()(std::uint32_t k) const {
    const CycleData<R>& d = this->d;
    const std::uint32_t i = d.sorted_node[k];
    const Vec3<R> xi = d.x[parity][i];
    const std::uint32_t count = d.row_count[k];
    Sum s;
    if (count <= d.row_capacity) {
      for (std::uint32_t e = 0; e < count; ++e) {
        const std::size_t at = row_at(d, k, e);
        add(s, i, xi, d.row_node[at], d.row_touch[at]);
      }
    } else {
      s = listed_again(k, i, xi);
    }
    d.contact[i] = s.f;
    warp_add(&d.run->contacts, s.touching);
    warp_add(&d.run->capped, s.capped);
  }
  // The contact of particle i, at xi, with node j (sum of radii `touch`) added to s.
  TSG_HD void add(Sum& s, std::uint32_t i, Vec3<R> xi, std::uint32_t j, R touch) const {
    const CycleData<R>& d = this->d;
    const R strength = d.params->strength;
    bool touching, capped;
    s.f += contact_force(xi, d.x[parity][j], i, j, touch,
                         d.scale ? pair_strength(strength, d.scale[i], d.scale[j]) : strength,
                         d.params->cap, touching, capped);
    if (touching && i < j) {
      ++s.touching;
      s.capped += capped;
    }
  }
  // A row longer than the capacity: its neighbours enumerated again from the cell list.
  TSG_HD Sum listed_again(std::uint32_t k, std::uint32_t i, Vec3<R> xi) const {
    Sum s;
    for_each_listed(list_source(this->d), k,
                    [&](std::uint32_t j, R touch) { add(s, i, xi, j, touch); });
    return s;
  }
};

// The traps of one node, summed in the order they were given.
template <class R>
struct Traps : RunningBody<R> {
  int parity = 0;
  TSG_HD void operator()(std::uint32_t g) const {
    const CycleData<R>& d = this->d;
    const std::uint32_t node = d.trap_node[g];
    const Vec3<R> x = d.x[parity][node];
    Vec3<R> t{};
    for (std::uint32_t e = d.trap_start[g]; e < d.trap_start[g + 1]; ++e)
      t += trap_force(x, d.trap_target[e], d.trap_k[e]);
    d.trap[node] = t;
  }
};

template <class R>
struct ClearTraps : RunningBody<R> {
  TSG_HD void operator()(std::uint32_t g) const { this->d.trap[this->d.trap_node[g]] = {}; }
};

// Every force on node i and the thesis's update, in the cpu backend's order of summation. A
// fixed node is kinematic: it sums what it feels into its reaction and moves by its velocity.
template <class R>
struct Integrate : RunningBody<R> {
  int parity = 0;
  TSG_HD void operator()(std::uint32_t i) const {
    const CycleData<R>& d = this->d;
    step(i, add_springs(d.contact[i], d.x[parity][i], d.x[parity], d.spring_other, d.spring_rest,
                        d.spring_k, d.spring_offset[i], d.spring_offset[i + 1]));
  }
  // Node i's update once f, its contacts and springs, is summed.
  TSG_HD void step(std::uint32_t i, Vec3<R> f) const {
    const CycleData<R>& d = this->d;
    const CycleConstants<R>& p = *d.params;
    Vec3<R> x = d.x[parity][i], v = d.v[i];
    step_node(x, v, f, d.fixed[i] ? &d.reaction[d.fixed_slot[i]] : nullptr, p.keep,
              [&](Vec3<R>& g) {
                add_outside(
                    g, d.trap_groups ? d.trap[i] : Vec3<R>{}, p.gravity, d.external != nullptr,
                    [&] { return d.external[i]; }, p.kick > 0,
                    [&] { return brownian_kick(p.seed, i, d.run->cycle, p.kick); });
              });
    d.x[1 - parity][i] = x;
    d.v[i] = v;
    if (!(is_finite(x) && is_finite(v))) atomic_min(&d.run->bad_node, i);
    if (d.is_particle[i]) check_moved(d, i, x);
  }
};

// The overdamped dynamics' forces on node i besides its springs (which its step sums
// implicitly): contacts, traps, gravity and constant force. A fixed node takes Integrate's
// cycle: its springs and contacts into its reaction, then its kinematic move.
template <class R>
struct ExplicitForces : RunningBody<R> {
  int parity = 0;
  TSG_HD void operator()(std::uint32_t i) const {
    const CycleData<R>& d = this->d;
    if (d.fixed[i]) return Integrate<R>{{d}, parity}(i);
    Vec3<R> f = d.contact[i];
    add_outside(
        f, d.trap_groups ? d.trap[i] : Vec3<R>{}, d.params->gravity, d.external != nullptr,
        [&] { return d.external[i]; }, false, [] { return Vec3<R>{}; });
    d.explicit_force[i] = f;
  }
};

// A free node placed where the overdamped step took it (positions in double, kept by the
// step), its velocity the displacement of the cycle.
template <class R>
struct Displace : RunningBody<R> {
  int parity = 0;
  const Vec3d* solved = nullptr;
  const Vec3d* step = nullptr;
  TSG_HD void operator()(std::uint32_t i) const {
    const CycleData<R>& d = this->d;
    if (d.fixed[i]) return;
    const Vec3<R> x = solved[i].operator Vec3<R>(), v = step[i].operator Vec3<R>();
    d.x[1 - parity][i] = x;
    d.v[i] = v;
    if (!(is_finite(x) && is_finite(v))) atomic_min(&d.run->bad_node, i);
    if (d.is_particle[i]) check_moved(d, i, x);
  }
};

template <class R>
struct EndCycle : RunningBody<R> {
  TSG_HD void operator()(std::uint32_t) const {
    RunCounters& run = *this->d.run;
    ++run.cycles_done;
    ++run.cycle;
    if (run.bad_node != std::numeric_limits<std::uint32_t>::max()) run.stopped = 1;
  }
};

// A fixed node placed, with the velocity it moves with from the next cycle.
template <class R>
struct Move {
  std::uint32_t node;
  Vec3<R> x, v;
};

// Between runs: move m of `moves` applied to the current positions.
template <class R>
struct ApplyMoves {
  CycleData<R> d;
  int parity = 0;
  const Move<R>* moves = nullptr;
  TSG_HD bool active() const { return true; }
  TSG_HD void operator()(std::uint32_t m) const {
    const Move<R> move = moves[m];
    d.x[parity][move.node] = move.x;
    d.v[move.node] = move.v;
    if (d.is_particle[move.node]) check_moved(d, move.node, move.x);
  }
};

}  // namespace tsg::cuda
