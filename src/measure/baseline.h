// The spring-compound baseline against the filament (thesis section 4.5): a chain of particles
// on a line with springs to every neighbour within a cutoff, its first particles clamped and its
// last ones pushed like the cantilever's. It has no bending stiffness, so it reaches no
// equilibrium: its end drifts on as long as it runs.
#pragma once

#include <cstdint>
#include <memory>

#include "core/backend.h"

namespace tsg {

// End deflection of n particles (springs k = 0.1 within 2.5 diameters), the first `clamped`
// fixed and the last `pushed` pushed by `push` each along +y, after `cycles` cycles on
// `backend`.
double compound_deflection(std::unique_ptr<Backend> backend, std::uint32_t n, double push,
                           std::uint32_t clamped, std::uint32_t pushed, std::uint64_t cycles);

}  // namespace tsg
