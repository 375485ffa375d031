// A small scene for the overdamped dynamics that touches every term of its step: a clamped
// filament (3 sections of 5, stiff springs) in water at 300 K, three free beads pressed into it
// (contacts), a trap on its end, a constant force on a bead and gravity; the clamp's fixed nodes
// feel the springs and contacts as reactions. For comparing backends step by step.
#pragma once

#include "core/simulation.h"
#include "measure/bend.h"
#include "measure/thermal.h"

namespace tsg::test {

struct OverdampedScene {
  System system;
  Environment environment;
  std::uint32_t end = 0, bead = 0;
};

inline OverdampedScene overdamped_scene() {
  TensegrityParams p;
  p.n_sections = 3;
  p.section_length = 5;
  // Stiff enough that kT at 300 K (2.2 here) stretches a spring by about sqrt(kT / k) = 0.2
  // diameters: the thesis's default 0.1 would stretch them by 5 (and LAMMPS loses a bond whose
  // ends drift farther apart than its ghost cut-off).
  p.k_pp = p.k_aa = p.k_ap = 50;
  Cantilever c = make_small_deflection_cantilever(p, 1);
  OverdampedScene s{std::move(c.system), liquid(1e-3, 300), c.object.particles.back(), 0};
  s.system.units = microtubule_units();
  const double tau1 = clamped_filament(p, s.environment).tau1_s;
  s.environment.time_step = tau1 / 10;
  s.environment.gravity = {0, -1e-3, 0};
  // Beads 0.8 diameters above three particles of the filament: overlapping it by 0.2.
  for (std::size_t k : {4u, 8u, 12u}) {
    const Vec3d x = s.system.nodes.position[c.object.particles[k]];
    s.bead = s.system.nodes.add(NodeKind::particle, x + Vec3d{0, 0.8, 0}, 0.5, 1);
  }
  return s;
}

// The scene's simulation on a backend, with its trap and force.
inline Simulation start(const OverdampedScene& s, std::unique_ptr<Backend> backend) {
  Simulation sim(s.system, std::move(backend), s.environment);
  const Vec3d end = s.system.nodes.position[s.end];
  sim.add_trap(s.end, end + Vec3d{0, 0.5, 0.2}, 0.05);
  sim.set_force(s.bead, {0.01, -0.02, 0});
  return sim;
}

}  // namespace tsg::test
