#include "net/nanover.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "view/appearance.h"

namespace tsg {

NanoverUnits::NanoverUnits(const Units& u)
    : nm_per_length(u.diameter_m * 1e9),
      ps_per_cycle(u.cycle_s * 1e12),
      force_per_kj_mol_nm(kj_per_mol_nm_n / u.force_n(1)),
      stiffness_per_kj_mol_nm2(kj_per_mol_nm2_n_per_m / (u.force_n(1) / u.diameter_m)) {}

FrameTopology frame_topology(const System& system) {
  FrameTopology t;
  const Nodes& n = system.nodes;
  t.index.assign(n.size(), -1);
  for (std::uint32_t i = 0; i < n.size(); ++i)
    if (n.kind[i] == NodeKind::particle) {
      t.index[i] = std::int64_t(t.nodes.size());
      t.nodes.push_back(i);
    }
  for (const Spring& s : system.springs)
    if (t.index[s.a] >= 0 && t.index[s.b] >= 0) {
      t.bonds.push_back(std::uint32_t(t.index[s.a]));
      t.bonds.push_back(std::uint32_t(t.index[s.b]));
    }
  return t;
}

namespace {

msgpack::Bytes positions_nm(const FrameTopology& t, const NodeState& state, double nm) {
  std::vector<float> p;
  p.reserve(t.nodes.size() * 3);
  for (std::uint32_t node : t.nodes) {
    const Vec3d& x = state.position[node];
    p.push_back(float(x.x * nm));
    p.push_back(float(x.y * nm));
    p.push_back(float(x.z * nm));
  }
  return msgpack::float32_bytes(p);
}

}  // namespace

msgpack::Map full_frame(const Scene& scene, const FrameTopology& t, const NodeState& state,
                        const NanoverUnits& u, std::uint64_t cycle) {
  const std::size_t n = t.nodes.size();
  std::vector<float> radii;
  msgpack::Bytes elements(n, 0), colours;
  const std::vector<Rgb> rgb = node_colours(scene, state, ColourBy::object);
  for (std::uint32_t node : t.nodes) {
    radii.push_back(float(scene.system.nodes.radius[node] * u.nm_per_length));
    for (float c : rgb[node])
      colours.push_back(std::uint8_t(std::lround(std::clamp(c, 0.f, 1.f) * 255)));
    colours.push_back(255);
  }
  // Each object is a residue of its own, all in one chain; so is each particle hand added after
  // the objects (named "hand"; the server's remote users' hands).
  std::vector<std::uint32_t> residue_of(n, 0);
  msgpack::Array residue_names, residue_ids;
  for (std::size_t k = 0; k < scene.objects.size(); ++k) {
    for (std::uint32_t node : scene.objects[k].nodes.particles)
      if (t.index[node] >= 0) residue_of[std::size_t(t.index[node])] = std::uint32_t(k);
    residue_names.push_back(scene.objects[k].name);
    residue_ids.push_back(std::to_string(k + 1));
  }
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t object = scene.system.nodes.object[t.nodes[i]];
    if (object < scene.objects.size()) continue;
    residue_of[i] = object;
    while (residue_names.size() <= object)
      residue_names.push_back("hand"), residue_ids.push_back(std::to_string(residue_names.size()));
  }
  if (residue_names.empty()) residue_names.push_back("none"), residue_ids.push_back("1");
  return {{"frame.index", 0},
          {"system.simulation.name", scene.file.stem().string()},
          {"system.simulation.counter", std::int64_t(cycle)},
          {"system.simulation.time", double(cycle) * u.ps_per_cycle},
          {"particle.count", std::int64_t(n)},
          {"particle.positions", positions_nm(t, state, u.nm_per_length)},
          {"particle.elements", elements},
          {"particle.radii", msgpack::float32_bytes(radii)},
          {"particle.colors", colours},
          {"particle.residues", msgpack::uint32_bytes(residue_of)},
          {"bond.pairs", msgpack::uint32_bytes(t.bonds)},
          {"residue.count", std::int64_t(residue_names.size())},
          {"residue.names", residue_names},
          {"residue.ids", residue_ids},
          {"residue.chains",
           msgpack::uint32_bytes(std::vector<std::uint32_t>(residue_names.size(), 0))},
          {"chain.count", 1},
          {"chain.names", msgpack::Array{"A"}}};
}

msgpack::Map positions_frame(const FrameTopology& t, const NodeState& state, const NanoverUnits& u,
                             std::uint64_t cycle, std::uint64_t index) {
  return {{"frame.index", std::int64_t(index)},
          {"system.simulation.counter", std::int64_t(cycle)},
          {"system.simulation.time", double(cycle) * u.ps_per_cycle},
          {"particle.positions", positions_nm(t, state, u.nm_per_length)}};
}

Interaction parse_interaction(const msgpack::Value& v, std::size_t count) {
  const auto field = [&](const char* key) -> const msgpack::Value& {
    const msgpack::Value* f = v.find(key);
    if (!f) throw std::invalid_argument(std::string("an interaction without '") + key + "'");
    return *f;
  };
  const auto number = [&](const char* key, double fallback) {
    const msgpack::Value* f = v.find(key);
    if (!f || f->is_nil()) return fallback;
    const double x = f->as_double();
    if (std::isnan(x)) throw std::invalid_argument(std::string("interaction '") + key + "' is NaN");
    return x;
  };
  if (!v.is_map())
    throw std::invalid_argument(std::string("an interaction that is ") + v.type_name() +
                                ", not a map");
  Interaction i;
  const msgpack::Array& p = field("position").as_array();
  if (p.size() != 3) throw std::invalid_argument("interaction 'position' must have 3 numbers");
  i.position_nm = {p[0].as_double(), p[1].as_double(), p[2].as_double()};
  if (!is_finite(i.position_nm))
    throw std::invalid_argument("interaction 'position' must be finite");
  for (const msgpack::Value& e : field("particles").as_array()) {
    const std::int64_t k = e.as_int();
    if (k < 0 || std::uint64_t(k) >= count)
      throw std::invalid_argument("interaction particle " + std::to_string(k) +
                                  " is not one of the " + std::to_string(count) + " particles");
    i.particles.push_back(std::uint32_t(k));
  }
  std::sort(i.particles.begin(), i.particles.end());
  i.particles.erase(std::unique(i.particles.begin(), i.particles.end()), i.particles.end());
  if (const msgpack::Value* t = v.find("interaction_type"); t && !t->is_nil())
    i.type = t->as_string();
  if (i.type != "gaussian" && i.type != "spring" && i.type != "constant")
    throw std::invalid_argument("interaction_type '" + i.type + "': gaussian, spring or constant");
  i.scale = number("scale", 1);
  i.max_force = number("max_force", 1e300);
  if (!(i.scale >= 0) || !std::isfinite(i.scale))
    throw std::invalid_argument("interaction 'scale' must be finite and >= 0");
  if (!(i.max_force >= 0)) throw std::invalid_argument("interaction 'max_force' must be >= 0");
  if (const msgpack::Value* o = v.find("owner.id"); o && o->is_string()) i.owner = o->as_string();
  return i;
}

std::vector<TrapPull> interaction_traps(const Interaction& i, const FrameTopology& t,
                                        const NodeState& state, const NanoverUnits& u, double cap) {
  std::vector<TrapPull> out;
  if (i.particles.empty()) return out;
  Vec3d centre{};
  for (std::uint32_t k : i.particles) centre += state.position[t.nodes[k]];
  centre = centre * (1.0 / double(i.particles.size()));
  const Vec3d position = i.position_nm * (1 / u.nm_per_length);
  const Vec3d d = centre - position;  // simulation lengths
  const double r_nm = norm(d) * u.nm_per_length;
  // The pull's stiffness along d, kJ/(mol nm^2), for the whole group.
  double k = 0;
  if (i.type == "spring")
    k = 2;
  else if (i.type == "gaussian")
    k = std::exp(-r_nm * r_nm / 2);
  else if (r_nm > 0)
    k = 1 / r_nm;
  k *= i.scale / double(i.particles.size());
  double stiffness = k * u.stiffness_per_kj_mol_nm2;
  if (r_nm > 0) stiffness = std::min(stiffness, i.max_force * u.force_per_kj_mol_nm / norm(d));
  stiffness = std::min(stiffness, cap);
  for (std::uint32_t k2 : i.particles) {
    const std::uint32_t node = t.nodes[k2];
    out.push_back({node, state.position[node] - d, stiffness});
  }
  return out;
}

}  // namespace tsg
