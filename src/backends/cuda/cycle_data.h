// The resident state of a cycle (cycle.h) as its bodies see it: raw pointers into device memory
// (or host memory, for the tests) and the small structs of parameters, counters and list state.
#pragma once

#include <cstdint>
#include <limits>

#include "backends/cuda/atomics.h"
#include "core/cell_grid.h"
#include "core/cycle_constants.h"
#include "core/neighbour_list.h"
#include "core/vec3.h"

namespace tsg::cuda {

// Counters of one run, uploaded zeroed at its start and read back at its end.
struct RunCounters {
  unsigned long long cycle = 0;  // number of the next cycle (keys the Brownian kicks)
  unsigned long long cycles_done = 0;
  unsigned long long contacts = 0, capped = 0, builds = 0;
  std::uint32_t bad_node = std::numeric_limits<std::uint32_t>::max();
  std::uint32_t stopped = 0;        // a cycle left a bad node: the rest of the run does nothing
  std::uint32_t force_rebuild = 0;  // rebuild at the first cycle (the exclusion changed)
  std::uint32_t max_row = 0;        // longest row of this run's builds, if over the capacity
};

// The neighbour-list state that persists between runs.
template <class R>
struct BuildState {
  typename OrderedKey<R>::type lo[3], hi[3];  // particle bounds, as ordered keys
  GridGeometry<R> grid;
  std::uint32_t rebuild = 1;   // a particle moved 0.45 skin since the build (or nothing built)
  std::uint32_t building = 0;  // this cycle rebuilds
  std::uint32_t excludes_bonded = 0;  // the exclusion the list was built with
  std::uint32_t tunes = 0;            // the skin tunes itself (core/neighbour_list.h)
  R skin = 0, move2 = 0;              // the list's skin and its rebuild_move2
  SkinTuner tuner;
  // The current list: the cycle of its build (its first), the candidates its build tested, the
  // pairs it holds; and how many lists there were.
  unsigned long long built_at = 0, candidates = 0, listed = 0, lists = 0;
};

// Every array of the resident state, as raw pointers (device or host memory alike).
template <class R>
struct CycleData {
  std::uint32_t nodes = 0, members = 0;  // members: the particles (the contact search's rows)
  std::uint32_t cell_capacity = 0;       // most cells a grid may have
  std::uint32_t row_capacity = 0;        // neighbour entries stored per row; longer rows are
                                         // enumerated again from the cell list when used
  std::uint32_t trap_groups = 0;         // nodes with traps
  std::uint32_t spring_entries = 0;      // of the CSR (two per spring)
  R max_radius = 0;
  Vec3<R>* x[2] = {};  // positions: x[p] is current at parity p, the cycle writes x[1 - p]
  Vec3<R>* v = nullptr;
  const R* radius = nullptr;
  const std::uint8_t* fixed = nullptr;
  const std::uint8_t* is_particle = nullptr;
  const std::uint32_t* particles = nullptr;   // member -> node
  const R* scale = nullptr;                   // per node contact scale, or null when all are 1
  const std::uint32_t* fixed_slot = nullptr;  // per node: a fixed node's index into reaction
  Vec3<R>* reaction = nullptr;                // per fixed node: its forces, summed over the run
  Vec3<R>* contact = nullptr;                 // per node, written by the contact step
  Vec3<R>* trap = nullptr;                    // per node, the traps' sum during a cycle
  Vec3<R>* explicit_force = nullptr;  // per node, the overdamped dynamics' forces besides springs
  const Vec3<R>* external = nullptr;  // per node, or null for none
  const std::uint32_t* spring_offset = nullptr;  // CSR of core/adjacency.h
  const std::uint32_t* spring_other = nullptr;
  const R* spring_rest = nullptr;
  const R* spring_k = nullptr;
  const std::uint32_t* bond_offset = nullptr;  // the springs between particles (adjacency.h)
  const std::uint32_t* bond_other = nullptr;
  const std::uint32_t* trap_start = nullptr;  // group g: traps [trap_start[g], trap_start[g+1])
  const std::uint32_t* trap_node = nullptr;   // group -> node
  const Vec3<R>* trap_target = nullptr;
  const R* trap_k = nullptr;
  std::uint32_t* cell_start = nullptr;     // cell_capacity + 1: counts, then (scanned) starts
  std::uint32_t* cell_fill = nullptr;      // cell_capacity: fill pointers of the scatter
  std::uint32_t* member_cell = nullptr;    // members
  std::uint32_t* sorted_member = nullptr;  // members, sorted by cell, by member within a cell
  std::uint32_t* sorted_node = nullptr;
  SortedParticle<R>* sorted = nullptr;  // positions and radii at the build
  Vec3<R>* x_build = nullptr;           // per node: position at the build (particles)
  std::uint32_t* row_count = nullptr;   // members: full length of each neighbour row
  std::uint32_t* row_node = nullptr;    // row_capacity x members, at row_at (bodies.h)
  R* row_touch = nullptr;
  const std::uint32_t* row_start = nullptr;  // members + 1, where rows are stored one after
                                             // another (the cpu backend's executor)
  std::uint32_t* scan_partial = nullptr;     // scratch of the exclusive scan
  RunCounters* run = nullptr;
  BuildState<R>* build = nullptr;
  const CycleConstants<R>* params = nullptr;  // the environment, uploaded before each run

  bool operator==(const CycleData&) const = default;
};

}  // namespace tsg::cuda
