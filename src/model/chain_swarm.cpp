#include "model/chain_swarm.h"

#include <cmath>
#include <numbers>
#include <string>

#include "core/error.h"
#include "core/philox.h"

namespace tsg {

double chain_swarm_box(const ChainSwarmParams& p) {
  return std::cbrt(double(p.chains) * double(p.length) / p.density);
}

System build_chain_swarm(const ChainSwarmParams& p) {
  if (p.chains == 0 || p.length == 0)
    throw ParameterError("chain swarm: chains and length must be >= 1");
  if (!(p.density > 0) || !std::isfinite(p.density))
    throw ParameterError("chain swarm: density must be > 0, got " + std::to_string(p.density));
  const double box = chain_swarm_box(p);
  System s;
  s.nodes.position.reserve(std::size_t(p.chains) * p.length);
  for (std::uint32_t c = 0; c < p.chains; ++c) {
    const Philox4 w = random_words(p.seed, c, 0, /*stream=*/1);
    const Philox4 w2 = random_words(p.seed, c, 1, /*stream=*/1);
    const Vec3d centre{open_unit<double>(w.v[0]) * box, open_unit<double>(w.v[1]) * box,
                       open_unit<double>(w.v[2]) * box};
    const double cz = 2 * open_unit<double>(w.v[3]) - 1;
    const double phi = 2 * std::numbers::pi * open_unit<double>(w2.v[0]);
    const double sz = std::sqrt(1 - cz * cz);
    const Vec3d dir{sz * std::cos(phi), sz * std::sin(phi), cz};
    const double half = 0.5 * (p.length - 1) * p.spacing;
    for (std::uint32_t b = 0; b < p.length; ++b) {
      const std::uint32_t id = s.nodes.add(NodeKind::particle,
                                           centre + dir * (b * p.spacing - half), p.radius, c);
      if (b > 0) s.add_spring(id - 1, id, p.k, SpringRole::particle_particle);
    }
  }
  return s;
}

}  // namespace tsg
