// The cpu backend: the one cycle (backends/cuda/cycle.h, the cuda backend's) on the host's cores,
// each step a loop shared by OpenMP (CpuExec in cpu.cpp): contacts from a neighbour list built
// with the sorted cell list, springs gathered per node from the CSR adjacency, physics from
// core/physics.h. On processors with AVX-512 the float backend updates blocks of sixteen nodes
// on SIMD lanes (backends/cpu_lanes.h), with the same bits. Every loop writes only its own
// index's entries and counts are added exactly, so results are bitwise identical for any
// thread count.
#pragma once

#include <memory>

#include "core/backend.h"

namespace tsg {

// R = float is the "cpu" backend; R = double is the same code in double precision, which the
// tests compare with the reference backend to separate algorithm errors from float rounding.
// threads = 0 uses all available cores, or one for systems too small to gain from more
// (automatic_threads in cpu.cpp). Contacts come from a Verlet neighbour list with the
// given skin (diameters; tuned_skin: it tunes itself, core/neighbour_list.h's SkinTuner),
// rebuilt when a particle has moved 0.45 skin. lanes = false keeps to the node-by-node code even
// where the processor has AVX-512 (the tests run both).
inline constexpr double tuned_skin = 0;
template <class R>
std::unique_ptr<Backend> make_cpu_backend(int threads = 0, double skin = tuned_skin,
                                          bool lanes = true);

}  // namespace tsg
