#include "scene/scene_topology.h"

#include <algorithm>
#include <cctype>
#include <limits>
#include <map>

namespace tsg {
namespace {

std::string residue_of(const std::string& type) {
  std::string r = type == "spring_compound" ? "SPR" : type.substr(0, 3);
  for (char& c : r) c = char(std::toupper(static_cast<unsigned char>(c)));
  return r;
}

}  // namespace

Topology scene_topology(const Scene& scene) {
  const Nodes& nodes = scene.system.nodes;
  Topology t;
  const Units& u = scene.units;
  t.angstrom_per_unit = u.real_length ? u.diameter_m * 1e10 : 1.0;
  t.mass_amu = u.mass_kg / 1.66053906660e-27;
  t.physical_time = scene.physical_time();
  t.ps_per_cycle = t.physical_time ? scene.time_s(1) * 1e12 : 1.0;

  std::map<std::tuple<std::string, std::string, std::string, std::string>, std::uint32_t> known;
  auto name_index = [&](const AtomName& n) {
    const auto [it, added] = known.try_emplace({n.element, n.name, n.residue, n.chain},
                                               std::uint32_t(t.names.size()));
    if (added) t.names.push_back(n);
    return it->second;
  };
  const std::uint32_t lone_particle = name_index({particle_element, "P", "NOD", ""});
  const std::uint32_t lone_anchor = name_index({anchor_element, "A", "NOD", ""});
  t.name_of.resize(nodes.size());
  t.residue_number.assign(nodes.size(), 0);
  for (std::size_t i = 0; i < nodes.size(); ++i)
    t.name_of[i] = nodes.kind[i] == NodeKind::anchor ? lone_anchor : lone_particle;

  for (std::size_t k = 0; k < scene.objects.size(); ++k) {
    const SceneObject& o = scene.objects[k];
    const ObjectNodes& n = o.nodes;
    const std::string chain(1, char('A' + k % 26));
    const std::string residue = residue_of(o.type);
    const auto number = std::int32_t(k + 1);
    const std::uint32_t particle = name_index({particle_element, "P", residue, chain});
    const std::uint32_t anchor = name_index({anchor_element, "A", residue, chain});
    for (std::size_t j = 0; j < n.particles.size(); ++j) {
      const std::uint32_t i = n.particles[j];
      const bool atom = j < n.atom_names.size();
      t.name_of[i] = atom ? name_index(n.atom_names[j]) : particle;
      t.residue_number[i] = atom ? n.residue_numbers[j] : number;
    }
    for (const auto& set : n.anchor_sets)
      for (std::uint32_t i : set) t.name_of[i] = anchor, t.residue_number[i] = number;
  }

  if (nodes.size()) {
    constexpr double inf = std::numeric_limits<double>::infinity();
    Vec3d lo{inf, inf, inf}, hi{-inf, -inf, -inf};
    for (std::size_t i = 0; i < nodes.size(); ++i) {
      const Vec3d x = nodes.position[i];
      const double r = nodes.radius[i];
      lo = {std::min(lo.x, x.x - r), std::min(lo.y, x.y - r), std::min(lo.z, x.z - r)};
      hi = {std::max(hi.x, x.x + r), std::max(hi.y, x.y + r), std::max(hi.z, x.z + r)};
    }
    const Vec3d side = hi - lo;
    const double margin = std::max(0.1 * std::max({side.x, side.y, side.z}), 1.0);
    t.box_origin = (lo - Vec3d{margin, margin, margin}) * t.angstrom_per_unit;
    t.box_size = (side + Vec3d{2 * margin, 2 * margin, 2 * margin}) * t.angstrom_per_unit;
  }
  return t;
}

}  // namespace tsg
