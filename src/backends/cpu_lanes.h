// The cpu backend's work on sixteen SIMD lanes (AVX-512, chosen at run time): the update of
// sixteen free nodes (springs, Brownian kicks, step), the code of core/ instantiated for lane
// types (cpu_lanes_avx512.cpp), giving bit for bit what the scalar code gives.
//
// The springs go in slices of sixteen consecutive nodes, one lane each, each lane taking its
// node's entries in their CSR order (core/adjacency.h). A slice is as wide as its node with the
// most entries; a shorter row is padded with entries that give no force.
//
// Each spring's stretch (spring_stretch, core/physics.h: its one square root and division) is
// computed once. A row of a slice (the j-th entries of its sixteen lanes) is either a writer,
// which computes the stretches of its entries from the positions (stretch_slice, a pass over
// every slice before the update), or a reader, which takes them from the writer rows of the
// springs' other ends with the sign turned (its constants are stored negated). A row reads
// when all its springs end in writer rows; rows are made readers from the last slice back, so
// the anchors of a tensegrity filament, which come after its particles, read their 80 % of the
// springs. Each force is still k times the end's stretch, summed in CSR order from the node's
// contact force: exactly what add_springs sums, since a stretch seen from the other end is the
// exact negative up to the sign of a zero, and a sum that starts at +0 never is -0, so adding
// either zero leaves it unchanged.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "core/adjacency.h"
#include "core/cycle_constants.h"
#include "core/vec3.h"

namespace tsg {

struct SpringSlices {
  static constexpr std::uint32_t lanes = 16;
  // Slice s holds nodes [lanes s, lanes (s + 1)) and its entries [start[s], start[s + 1]),
  // entry j of lane l at start[s] + lanes j + l; row r holds entries [lanes r, lanes (r + 1)).
  std::vector<std::uint32_t> start;
  std::vector<std::uint8_t> reader;  // per row
  std::vector<std::uint32_t> other;  // a writer's: the other node; a reader's: the entry it reads
  std::vector<float> rest, k;        // a reader's: no rest, k negated
  // The writers' stretches in this cycle (stretch_slice); one entry more, zero, for the readers'
  // padding.
  std::vector<float> stretch_x, stretch_y, stretch_z;

  std::size_t slices() const { return start.empty() ? 0 : start.size() - 1; }

  // `a` is the adjacency of `springs` (SpringAdjacency::build).
  static SpringSlices build(std::span<const Spring> springs, const SpringAdjacency<float>& a,
                            std::size_t node_count);
};

// Whether this processor has the lanes (AVX-512 Foundation, in x86-64 builds).
bool cpu_lanes_supported();

// The stretches of the writer rows of slice s, from the positions x (the first pass of a cycle).
void stretch_slice(SpringSlices& slices, std::size_t s, const Vec3f* x, std::size_t node_count);

// The spring forces on the nodes of slice s added to `contact` (their contact forces), into
// out[0, lanes), once every slice's stretches are computed; lanes past the last node give
// values to ignore.
void add_slice_springs(const SpringSlices& slices, std::size_t s, const Vec3f* contact,
                       std::size_t node_count, Vec3f* out);

// What the update of the nodes of a slice reads and writes: the cycle's arrays (CycleData).
struct LaneStep {
  const Vec3f* x;
  const Vec3f* contact;
  const Vec3f* trap;
  const Vec3f* external;  // null when there are no constant forces
  const Vec3f* x_build;
  const std::uint8_t* is_particle;
  Vec3f* x_next;
  Vec3f* v;
  CycleConstants<float> c;
  std::uint64_t cycle;
  float rebuild_move2;  // core/neighbour_list.h
};

// The nodes of slice s, all of them free and present, summed (once every slice's stretches are
// computed) and updated as Integrate (backends/cuda/bodies.h) updates one node; folds them into the first bad node and sets
// `rebuild` when a particle among them calls for a rebuild of the neighbour list.
void step_free_slice(const LaneStep& in, const SpringSlices& slices, std::size_t s,
                     std::uint32_t& bad, bool& rebuild);

}  // namespace tsg
