// The environment as the update of every node in a cycle reads it, in a backend's precision:
// derived once here for every backend (reference, cpu and cuda alike).
#pragma once

#include <cstdint>

#include "core/environment.h"
#include "core/physics.h"
#include "core/units.h"

namespace tsg {

template <class R>
struct CycleConstants {
  R keep = 1;      // velocity kept per cycle, 1 - drag
  R kick = 0;      // half width of the Brownian kicks (brownian_half_width), 0 for none
  R strength = 0;  // contacts: stiffness at first touch
  R cap = 0;       // contacts: largest force of one
  Vec3<R> gravity{};
  std::uint64_t seed = 0;  // key of the Brownian kicks
  std::uint32_t exclude_bonded = 0;
};

template <class R>
CycleConstants<R> cycle_constants(const Environment& env) {
  CycleConstants<R> c;
  c.keep = R(1) - R(env.drag);
  c.kick = brownian_half_width(R(env.temperature), R(env.drag));
  c.strength = R(env.collision_strength);
  c.cap = R(env.contact_force_cap);
  c.gravity = env.gravity.operator Vec3<R>();  // by name: nvcc 13 reads Vec3<R>(v) otherwise
  c.seed = env.seed;
  c.exclude_bonded = env.exclude_bonded_contacts ? 1 : 0;
  return c;
}

// The environment as the overdamped step reads it, in simulation units of length and force and
// in seconds (docs/model.md): a node's drag coefficient is viscosity x its drag length.
struct OverdampedConstants {
  double time_step = 0;     // s
  double kT = 0;            // simulation energy
  double viscosity = 0;     // force s / diameter^2
  double implicitness = 1;  // theta of the particles' rows
  std::uint32_t newton_iterations = 0;
  std::uint64_t seed = 0;  // key of the random displacements
};

inline constexpr double boltzmann_j_per_k = 1.380649e-23;

inline OverdampedConstants overdamped_constants(const Environment& env, const Units& u) {
  OverdampedConstants c;
  c.time_step = env.time_step;
  c.kT = boltzmann_j_per_k * env.temperature_kelvin / u.energy_j(1);
  c.viscosity = env.viscosity * u.diameter_m * u.diameter_m / u.force_n(1);
  c.implicitness = env.implicitness;
  c.newton_iterations = env.newton_iterations;
  c.seed = env.seed;
  return c;
}

}  // namespace tsg
