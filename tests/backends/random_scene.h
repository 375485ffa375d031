// A random scene touching every force term: particles of several radii on a jittered lattice
// (some overlapping), anchors among them, springs to near neighbours with different constants at
// the two ends, fixed nodes (some moving kinematically), particles that touch harder (contact
// scale), constant forces, traps and Brownian motion.
#pragma once

#include <cstdint>

#include "core/philox.h"
#include "core/simulation.h"

namespace tsg::test {

struct RandomScene {
  System system;
  ExternalForces external;
};

struct SceneShape {
  int edge = 7;         // lattice of edge^3 nodes, spacing 1
  double jitter = 0.2;  // of lattice positions
  double radius_min = 0.35;
  double radius_span = 0.15;
};

inline RandomScene random_scene(std::uint64_t seed, SceneShape shape = {}) {
  const int edge = shape.edge;
  RandomScene s;
  Nodes& n = s.system.nodes;
  std::uint32_t counter = 0;
  auto u = [&] { return open_unit<double>(random_words(seed, counter++, 0, 7).v[0]); };
  for (int z = 0; z < edge; ++z)
    for (int y = 0; y < edge; ++y)
      for (int x = 0; x < edge; ++x) {
        const double j = shape.jitter;
        const Vec3d p{x + j * (u() - 0.5), y + j * (u() - 0.5), z + j * (u() - 0.5)};
        const bool anchor = u() < 0.15;
        n.add(anchor ? NodeKind::anchor : NodeKind::particle, p,
              shape.radius_min + shape.radius_span * u(), 0, u() < 0.03);
      }
  const std::size_t count = n.size();
  for (std::uint32_t i = 0; i < count; ++i) {
    if (n.fixed[i] && u() < 0.5) n.velocity[i] = {0.002 * (u() - 0.5), 0.002 * (u() - 0.5), 0.001};
    if (u() < 0.1) n.contact_scale[i] = 1 + u();
  }
  for (std::uint32_t i = 0; i < count; ++i)
    for (std::uint32_t j = i + 1; j < count; ++j)
      if (norm(n.position[i] - n.position[j]) < 1.2 && u() < 0.5) {
        const double rest = norm(n.position[i] - n.position[j]) * (0.9 + 0.2 * u());
        s.system.springs.push_back({i, j, rest, 0.02 + 0.1 * u(), 0.02 + 0.1 * u(),
                                    SpringRole::generic, SpringRole::generic});
      }
  s.external.force.assign(count, {});
  for (std::uint32_t i = 0; i < count; i += 11) s.external.force[i] = {0.002, -0.001, 0.0005};
  s.external.traps.push_back({3, {2.0, 2.5, 3.0}, 0.01});
  s.external.traps.push_back({std::uint32_t(count / 2), {-1.0, 0.0, 1.0}, 0.02});
  return s;
}

inline Environment random_scene_environment() {
  Environment env;
  env.drag = 0.1;
  env.temperature = 1e-5;
  env.seed = 42;
  env.collision_strength = 0.05;
  env.contact_force_cap = 0.05;
  env.gravity = {0, 0, -1e-4};
  env.exclude_bonded_contacts = false;  // contacts across springs too: the harder case
  return env;
}

}  // namespace tsg::test
