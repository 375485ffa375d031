#include "model/tensegrity.h"

#include <cmath>
#include <numbers>
#include <string>

#include "core/error.h"

namespace tsg {

template <>
const ParameterTable<TensegrityParams>& parameters<TensegrityParams>() {
  using T = TensegrityParams;
  static const ParameterTable<T> table{
      "object: tensegrity",
      {{"k_pp", &T::k_pp, "force/diameter", positive, "particle-particle springs (the chain)"},
       {"k_aa", &T::k_aa, "force/diameter", positive,
        "anchor-anchor springs (in a set, the bridges and braces)"},
       {"k_ap", &T::k_ap, "force/diameter", positive,
        "anchor-to-particle springs, as felt by the particle"},
       {"k_pa", &T::k_pa, "force/diameter", non_negative,
        "the same springs as felt by the anchor; 0: 1 / (particles its set joins), the thesis's "
        "Eq. 17 (the overdamped dynamics takes one value for all: docs/model.md)"},
       {"anchor_distance", &T::anchor_distance, "diameters", positive,
        "anchor to the centre of its set"},
       {"n_sections", &T::n_sections, "", from_to(1, 1e6), "number of sections"},
       {"section_length", &T::section_length, "particles", from_to(1, 1e6),
        "particles per section"},
       {"bridge", &T::bridge, "sets", non_negative,
        "each anchor joined to its match this many sets further on (below n_sections)"},
       {"radius", &T::particle_radius, "diameters", positive, "particle radius"},
       {"twist_brace", &T::twist_brace, "", any_finite,
        "X-bracing between neighbouring anchor sets: torsional stiffness (not in the thesis)"},
       {"bridge_all_corners", &T::bridge_all_corners, "", any_finite,
        "each anchor bridged to all four anchors of the bridged set (Fig. 18's other reading)"}}};
  return table;
}

void validate(const TensegrityParams& p) {
  check_ranges(p, "tensegrity: ");
  if (p.bridge >= p.n_sections)
    throw ParameterError("tensegrity: bridge must be below n_sections (" +
                         std::to_string(p.n_sections) + "), got " + std::to_string(p.bridge) +
                         "; bridge 0 joins no anchor sets directly");
  // Node indices are 32-bit: a filament of more than 2^31 nodes is refused before anything is
  // allocated (the node counts multiply in 64 bits here).
  const double nodes = double(p.n_sections) * (double(p.section_length) + 4.0) + 4.0;
  if (nodes > double(max_filament_nodes))
    throw ParameterError("tensegrity: n_sections x section_length gives " + number(nodes) +
                         " nodes; a filament has at most " + number(double(max_filament_nodes)));
}

std::vector<SpringRole> spring_roles(std::string_view key) {
  if (key == "k_pp") return {SpringRole::particle_particle};
  if (key == "k_aa") return {SpringRole::anchor_anchor, SpringRole::bridge, SpringRole::brace};
  if (key == "k_ap") return {SpringRole::anchor_particle};
  if (key == "k_pa") return {SpringRole::particle_anchor};
  return {};
}

TensegrityCounts tensegrity_counts(const TensegrityParams& p) {
  const std::uint32_t n = p.n_sections, l = p.section_length, sets = n + 1;
  TensegrityCounts c{};
  c.particles = n * l;
  c.anchors = 4 * sets;
  c.particle_springs = n * l - 1;
  c.anchor_particle = 4 * 2 * n * l;  // every section has two flanking sets of 4 anchors
  c.anchor_anchor = 6 * sets;
  c.bridges = p.bridge > 0 ? (p.bridge_all_corners ? 16 : 4) * (sets - p.bridge) : 0;
  c.braces = p.twist_brace ? 8 * n : 0;
  return c;
}

double rod_drag_length(double length, double diameter) {
  const double p = length / diameter;
  const double end_correction = 0.312 + 0.565 / p - 0.100 / (p * p);
  return 3 * std::numbers::pi * length / (std::log(p) + end_correction);
}

double tensegrity_length(const TensegrityParams& p) {
  return double(p.n_sections) * double(p.section_length) - 1.0;
}

ObjectNodes add_tensegrity(System& system, const TensegrityParams& p, const CentreLine& line,
                           std::uint32_t object_id) {
  validate(p);
  const double length = tensegrity_length(p);
  if (line.length() < length - 1e-9)
    throw ParameterError("tensegrity: the path is " + number(line.length()) +
                         " diameters long, the filament needs " + number(length) +
                         " (n_sections x section_length - 1)");
  ObjectNodes obj;
  obj.id = object_id;
  obj.first_spring = system.springs.size();
  Nodes& nodes = system.nodes;
  const std::uint32_t count = p.n_sections * p.section_length;
  for (std::uint32_t i = 0; i < count; ++i)
    obj.particles.push_back(
        nodes.add(NodeKind::particle, line.point(double(i)), p.particle_radius, object_id));
  // The particles share the drag of a rod of the chain's length and diameter.
  const double share = rod_drag_length(double(count), 2 * p.particle_radius) / double(count);
  for (std::uint32_t i : obj.particles) nodes.drag_length[i] = share;
  for (std::uint32_t i = 1; i < count; ++i)
    system.add_spring(obj.particles[i - 1], obj.particles[i], p.k_pp,
                      SpringRole::particle_particle);

  // Anchor set s flanks sections s-1 and s, half a diameter beyond the particles it ends.
  std::vector<double> set_arc;
  for (std::uint32_t s = 0; s <= p.n_sections; ++s)
    set_arc.push_back(double(s) * double(p.section_length) - 0.5);
  const std::vector<Frame> frames = line.frames(set_arc);
  const double a = p.anchor_distance;
  for (std::uint32_t s = 0; s <= p.n_sections; ++s) {
    const Frame& f = frames[s];
    const Vec3d corner[4] = {f.normal * a, f.binormal * a, -f.normal * a, -f.binormal * a};
    std::array<std::uint32_t, 4> set{};
    for (int c = 0; c < 4; ++c)
      set[c] = nodes.add(NodeKind::anchor, f.point + corner[c], 0.0, object_id);
    obj.anchor_sets.push_back(set);
    // The square's 4 sides and 2 diagonals hold the set's shape.
    for (int c = 0; c < 4; ++c)
      system.add_spring(set[c], set[(c + 1) % 4], p.k_aa, SpringRole::anchor_anchor);
    system.add_spring(set[0], set[2], p.k_aa, SpringRole::anchor_anchor);
    system.add_spring(set[1], set[3], p.k_aa, SpringRole::anchor_anchor);
    // Joined to every particle of the sections beside it; the anchor end feels
    // k_pa = 1 / (particles joined to that anchor) (thesis Eq. 17).
    const std::uint32_t first = s == 0 ? 0 : (s - 1) * p.section_length;
    const std::uint32_t last = s == p.n_sections ? count : (s + 1) * p.section_length;
    const double k_pa = p.k_pa > 0 ? p.k_pa : 1.0 / double(last - first);
    for (int c = 0; c < 4; ++c)
      for (std::uint32_t i = first; i < last; ++i) {
        const std::uint32_t k = system.add_spring(obj.particles[i], set[c], p.k_ap,
                                                  SpringRole::anchor_particle);
        system.springs[k].k_b = k_pa;
        system.springs[k].role_b = SpringRole::particle_anchor;
      }
  }
  // Bridge connection b: each anchor to the matching corner of the set b further on (or to
  // all four of its anchors).
  if (p.bridge > 0)
    for (std::uint32_t s = 0; s + p.bridge <= p.n_sections; ++s)
      for (int c = 0; c < 4; ++c)
        for (int d = 0; d < 4; ++d)
          if (p.bridge_all_corners || d == c)
            system.add_spring(obj.anchor_sets[s][c], obj.anchor_sets[s + p.bridge][d], p.k_aa,
                              SpringRole::bridge);
  if (p.twist_brace)
    for (std::uint32_t s = 0; s < p.n_sections; ++s)
      for (int c = 0; c < 4; ++c)
        for (int side : {1, 3})  // both neighbouring corners: no handedness
          system.add_spring(obj.anchor_sets[s][c], obj.anchor_sets[s + 1][(c + side) % 4], p.k_aa,
                            SpringRole::brace);
  obj.spring_count = system.springs.size() - obj.first_spring;
  return obj;
}

}  // namespace tsg
