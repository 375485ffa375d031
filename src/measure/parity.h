// Two backends run from the same start and seed for the same cycles: the largest distance
// between a node's positions on the two (the demo's check of a fast backend against the
// reference).
#pragma once

#include <cstdint>
#include <memory>

#include "core/backend.h"

namespace tsg {

double backend_divergence(const System& system, const Environment& env, std::uint64_t cycles,
                          std::unique_ptr<Backend> a, std::unique_ptr<Backend> b);

}  // namespace tsg
