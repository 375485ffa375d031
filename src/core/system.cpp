#include "core/system.h"

#include <cmath>
#include <numbers>
#include <string>

#include "core/error.h"
#include "core/parameters.h"

namespace tsg {

const char* to_string(SpringRole role) {
  switch (role) {
    case SpringRole::generic: return "generic";
    case SpringRole::particle_particle: return "pp";
    case SpringRole::anchor_anchor: return "aa";
    case SpringRole::anchor_particle: return "ap";
    case SpringRole::particle_anchor: return "pa";
    case SpringRole::bridge: return "bridge";
    case SpringRole::brace: return "brace";
    case SpringRole::joint: return "joint";
  }
  return "?";
}

std::uint32_t Nodes::add(NodeKind k, Vec3d x, double r, std::uint32_t object_id, bool is_fixed) {
  position.push_back(x);
  velocity.push_back({});
  radius.push_back(r);
  kind.push_back(k);
  fixed.push_back(is_fixed ? 1 : 0);
  object.push_back(object_id);
  contact_scale.push_back(1.0);
  drag_length.push_back(k == NodeKind::particle ? 6 * std::numbers::pi * r : 0.0);
  return std::uint32_t(position.size() - 1);
}

std::uint32_t System::add_spring(std::uint32_t a, std::uint32_t b, double k, SpringRole role) {
  const double rest = norm(nodes.position.at(b) - nodes.position.at(a));
  springs.push_back({a, b, rest, k, k, role, role});
  return std::uint32_t(springs.size() - 1);
}

std::size_t System::particle_count() const {
  std::size_t n = 0;
  for (NodeKind k : nodes.kind) n += k == NodeKind::particle;
  return n;
}

namespace {
std::string vec(Vec3d v) {
  std::string s = "(";  // appended, not added: GCC 12 warns of a false overlap (-Wrestrict)
  s.append(number(v.x)).append(", ").append(number(v.y)).append(", ").append(number(v.z));
  return s.append(")");
}
}  // namespace

void validate(const System& s) {
  const Nodes& n = s.nodes;
  const std::size_t count = n.size();
  if (n.velocity.size() != count || n.radius.size() != count || n.kind.size() != count ||
      n.fixed.size() != count || n.object.size() != count || n.contact_scale.size() != count ||
      n.drag_length.size() != count)
    throw ParameterError("nodes: the per-node arrays have different lengths");
  if (count > std::size_t(UINT32_MAX)) throw ParameterError("nodes: more than 2^32 - 1 nodes");
  for (std::size_t i = 0; i < count; ++i) {
    const std::string node = "node " + std::to_string(i) + ": ";
    if (!std::isfinite(n.radius[i]) || n.radius[i] < 0)
      throw ParameterError(node + "radius must be finite and >= 0, got " + number(n.radius[i]));
    if (!is_finite(n.position[i]) || !coordinate.contains(n.position[i].x) ||
        !coordinate.contains(n.position[i].y) || !coordinate.contains(n.position[i].z))
      throw ParameterError(node + "position must be within " + number(max_coordinate) +
                           " diameters of the origin, got " + vec(n.position[i]));
    if (!is_finite(n.velocity[i]))
      throw ParameterError(node + "velocity must be finite, got " + vec(n.velocity[i]));
    if (!std::isfinite(n.contact_scale[i]) || n.contact_scale[i] < 0)
      throw ParameterError(node + "contact scale must be finite and >= 0, got " +
                           number(n.contact_scale[i]));
    if (!std::isfinite(n.drag_length[i]) || n.drag_length[i] < 0)
      throw ParameterError(node + "drag length must be finite and >= 0, got " +
                           number(n.drag_length[i]));
    if (n.kind[i] != NodeKind::particle && n.kind[i] != NodeKind::anchor)
      throw ParameterError(node + "kind must be particle or anchor");
  }
  for (std::size_t i = 0; i < s.springs.size(); ++i) {
    const Spring& sp = s.springs[i];
    const std::string spring = "spring " + std::to_string(i) + " (" + std::to_string(sp.a) + "-" +
                               std::to_string(sp.b) + "): ";
    if (sp.a >= count || sp.b >= count)
      throw ParameterError(spring + "node index out of range (" + std::to_string(count) +
                           " nodes)");
    if (sp.a == sp.b) throw ParameterError(spring + "joins a node to itself");
    if (!std::isfinite(sp.rest) || sp.rest < 0)
      throw ParameterError(spring + "rest length must be finite and >= 0, got " + number(sp.rest));
    if (!std::isfinite(sp.k_a) || !std::isfinite(sp.k_b))
      throw ParameterError(spring + "spring constants must be finite, got " + number(sp.k_a) +
                           " and " + number(sp.k_b));
  }
}

}  // namespace tsg
