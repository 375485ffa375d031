// Swarms of straight bead-spring chains (particles joined to their neighbours along the chain),
// placed with random centres and orientations in a cube whose size gives the requested number
// density. The engine's test and benchmark scene; chains may start crossing each other.
#pragma once

#include <cstdint>

#include "core/system.h"

namespace tsg {

struct ChainSwarmParams {
  std::uint32_t chains = 100;
  std::uint32_t length = 100;  // particles per chain
  double density = 0.1;        // particles per cubic diameter, sets the cube's edge
  double spacing = 1.0;        // rest distance of consecutive particles, diameters
  double k = 0.2;              // spring constant (both ends)
  double radius = 0.5;
  std::uint64_t seed = 1;
};

// Throws ParameterError for non-positive sizes or density.
System build_chain_swarm(const ChainSwarmParams& p);

// Edge of the cube the swarm is placed in.
double chain_swarm_box(const ChainSwarmParams& p);

}  // namespace tsg
