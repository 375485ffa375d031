// The cpu backend's work on sixteen SIMD lanes (AVX-512, chosen at run time): the update of
// sixteen free nodes (springs, Brownian kicks, step), the code of core/ instantiated for lane
// types (cpu_lanes_avx512.cpp), giving bit for bit what the scalar code gives.
//
// The springs go in slices of sixteen consecutive nodes, one lane each, each lane taking its
// node's entries in their CSR order (core/adjacency.h). A slice is as wide as its node with the
// most entries; a shorter row is padded with springs from the node to itself, which give no
// force (coincident ends), so every lane sums exactly what add_springs (core/physics.h) sums.
#pragma once

#include <cstdint>
#include <vector>

#include "core/adjacency.h"
#include "core/cycle_constants.h"
#include "core/vec3.h"

namespace tsg {

struct SpringSlices {
  static constexpr std::uint32_t lanes = 16;
  // Slice s holds nodes [lanes s, lanes (s + 1)) and its entries [start[s], start[s + 1]),
  // entry j of lane l at start[s] + lanes j + l.
  std::vector<std::uint32_t> start;
  std::vector<std::uint32_t> other;
  std::vector<float> rest, k;
  std::uint32_t last_node = 0;  // node count - 1

  std::size_t slices() const { return start.empty() ? 0 : start.size() - 1; }

  static SpringSlices build(const SpringAdjacency<float>& a, std::size_t node_count);
};

// Whether this processor has the lanes (AVX-512 Foundation, in x86-64 builds).
bool cpu_lanes_supported();

// The spring forces on the nodes of slice s added to `contact` (their contact forces), into
// out[0, lanes); lanes past the last node give values to ignore.
void add_slice_springs(const SpringSlices& slices, std::size_t s, const Vec3f* x,
                       std::size_t node_count, const Vec3f* contact, Vec3f* out);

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

// The nodes of slice s, all of them free and present, summed and updated as Integrate
// (backends/cuda/bodies.h) updates one node; folds them into the first bad node and sets
// `rebuild` when a particle among them calls for a rebuild of the neighbour list.
void step_free_slice(const LaneStep& in, const SpringSlices& slices, std::size_t s,
                     std::uint32_t& bad, bool& rebuild);

}  // namespace tsg
