// Global parameters of the surroundings. They are data: any of them may change between any two
// cycles (from the viewer, a script or the network) without rebuilding the simulation.
#pragma once

#include <cstdint>
#include <string>

#include "core/parameters.h"
#include "core/vec3.h"

namespace tsg {

// The two dynamics (docs/model.md): "thesis", the thesis's update in simulation units (drag,
// temperature, gravity per cycle), and "overdamped", Brownian dynamics in physical time
// (viscosity, temperature_kelvin, time_step; one cycle is one time step).
struct Environment {
  std::string dynamics = "thesis";
  double drag = 0.05;                   // k_drag in [0, 1): velocity kept per cycle is 1 - drag
  Vec3d gravity{};                      // velocity increment per cycle on every free node
  double collision_strength = 0.05;     // contact stiffness at first touch (force per diameter)
  double contact_force_cap = 0.1;       // largest force of one contact, so overlaps cannot launch
  double temperature = 0;               // kT in simulation units (diameter^2 / cycle^2, unit mass)
  std::uint64_t seed = 1;               // key of the Brownian forces
  bool exclude_bonded_contacts = true;  // no contact force between nodes joined by a spring
  // The overdamped dynamics.
  double viscosity = 1e-3;              // Pa s (water at 20 C)
  double temperature_kelvin = 0;        // K; kT = k_B T
  double time_step = 1e-5;              // s, one cycle
  double implicitness = 0.5;            // theta of the particles' semi-implicit step, in [0.5, 1]
  std::uint32_t newton_iterations = 0;  // on the nonlinear step, after the linearised one

  bool overdamped() const { return dynamics == "overdamped"; }
};

template <>
const ParameterTable<Environment>& parameters<Environment>();

// Throws ParameterError naming the first invalid parameter and its value.
void validate(const Environment& env);

}  // namespace tsg
