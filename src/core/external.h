// Forces from outside the particle system: a constant force per node (a bending load, a push)
// and trap springs that pull a node towards a target point that may move every cycle (optical
// traps, the mouse, a hand).
#pragma once

#include <cstdint>
#include <vector>

#include "core/vec3.h"

namespace tsg {

struct Trap {
  std::uint32_t node = 0;
  Vec3d target{};
  double stiffness = 0;
};

struct ExternalForces {
  std::vector<Vec3d> force;  // per node; empty means none
  std::vector<Trap> traps;   // applied in this order
};

}  // namespace tsg
