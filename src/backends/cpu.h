// The cpu backend: OpenMP over blocks of sixteen nodes, springs gathered per node from the CSR
// adjacency, contacts from a neighbour list built with the sorted cell list, physics from
// core/physics.h (the functions the cuda backend reuses). On processors with AVX-512 the float
// backend runs blocks on sixteen SIMD lanes (backends/cpu_lanes.h), with the same bits.
// Every parallel loop writes only its own node's entries and reductions are exact (integer
// counts, min/max), so results are bitwise identical for any thread count.
#pragma once

#include <memory>

#include "core/backend.h"

namespace tsg {

// R = float is the "cpu" backend; R = double is the same code in double precision, which the
// tests compare with the reference backend to separate algorithm errors from float rounding.
// threads = 0 uses all available cores, or one for systems too small to gain from more
// (automatic_threads in cpu.cpp). Contacts come from a Verlet neighbour list with the
// given skin (diameters), rebuilt from the sorted cell list when a particle has moved 0.45 skin.
// lanes = false keeps to the node-by-node code even where the processor has AVX-512 (the tests
// run both).
inline constexpr double default_skin = 0.8;
template <class R>
std::unique_ptr<Backend> make_cpu_backend(int threads = 0, double skin = default_skin,
                                          bool lanes = true);

}  // namespace tsg
