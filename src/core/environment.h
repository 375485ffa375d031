// Global parameters of the surroundings. They are data: any of them may change between any two
// cycles (from the viewer, a script or the network) without rebuilding the simulation.
#pragma once

#include <cstdint>

#include "core/parameters.h"
#include "core/vec3.h"

namespace tsg {

struct Environment {
  double drag = 0.05;                   // k_drag in [0, 1): velocity kept per cycle is 1 - drag
  Vec3d gravity{};                      // velocity increment per cycle on every free node
  double collision_strength = 0.05;     // contact stiffness at first touch (force per diameter)
  double contact_force_cap = 0.1;       // largest force of one contact, so overlaps cannot launch
  double temperature = 0;               // kT in simulation units (diameter^2 / cycle^2, unit mass)
  std::uint64_t seed = 1;               // key of the Brownian forces
  bool exclude_bonded_contacts = true;  // no contact force between nodes joined by a spring
};

template <>
const ParameterTable<Environment>& parameters<Environment>();

// Throws ParameterError naming the first invalid parameter and its value.
void validate(const Environment& env);

}  // namespace tsg
