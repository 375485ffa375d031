#include "model/spring_compound.h"

#include <cmath>

#include "core/error.h"
#include "model/close_pairs.h"

namespace tsg {

template <>
const ParameterTable<SpringCompoundParams>& parameters<SpringCompoundParams>() {
  using C = SpringCompoundParams;
  static const ParameterTable<C> table{
      "object: spring_compound",
      {{"size", &C::size, "points", at_least_one, "lattice points along x, y, z"},
       {"spacing", &C::spacing, "diameters", positive, "between lattice points"},
       {"cutoff", &C::cutoff, "diameters", non_negative,
        "a spring to every point closer than this (0: 1.5 x spacing)"},
       {"k_spring", &C::k_spring, "force/diameter", positive, "constant of every spring"},
       {"radius", &C::radius, "diameters", positive, "particle radius"}}};
  return table;
}

std::vector<Vec3d> lattice_points(std::array<std::uint32_t, 3> size, double spacing) {
  std::vector<Vec3d> out;
  for (std::uint32_t z = 0; z < size[2]; ++z)
    for (std::uint32_t y = 0; y < size[1]; ++y)
      for (std::uint32_t x = 0; x < size[0]; ++x)
        out.push_back(Vec3d{double(x), double(y), double(z)} * spacing);
  return out;
}

ObjectNodes add_spring_compound(System& system, const std::vector<Vec3d>& points, double cutoff,
                                double k, double particle_radius, std::uint32_t object_id) {
  if (points.empty()) throw ParameterError("spring compound: no particles");
  require_positive("spring compound: cutoff", cutoff);
  require_positive("spring compound: k", k);
  ObjectNodes obj;
  obj.id = object_id;
  obj.first_spring = system.springs.size();
  for (const Vec3d& p : points)
    obj.particles.push_back(system.nodes.add(NodeKind::particle, p, particle_radius, object_id));
  for_each_candidate_pair(points, cutoff, [&](std::uint32_t i, std::uint32_t j) {
    if (norm(points[j] - points[i]) < cutoff)
      system.add_spring(obj.particles[i], obj.particles[j], k, SpringRole::particle_particle);
  });
  obj.spring_count = system.springs.size() - obj.first_spring;
  return obj;
}

}  // namespace tsg
