#include "molecule/molecule_model.h"

#include <cmath>

#include "core/error.h"
#include "model/close_pairs.h"
#include "model/spring_compound.h"
#include "molecule/kmeans.h"

namespace tsg {
namespace {

Vec3d centroid(const Molecule& m) {
  Vec3d c{};
  for (const Atom& a : m.atoms) c += a.position * (1.0 / double(m.atoms.size()));
  return c;
}

}  // namespace

template <>
const ParameterTable<MoleculeModelParams>& parameters<MoleculeModelParams>() {
  using M = MoleculeModelParams;
  static const ParameterTable<M> table{
      "object: molecule",
      {{"angstrom_per_unit", &M::angstrom_per_unit, "Angstrom", positive,
        "one length unit (default: the scene's units, else 3.4)"},
       {"cutoff_angstrom", &M::cutoff_angstrom, "Angstrom", positive,
        "atomic model: a spring to every atom closer than this"},
       {"k_spring", &M::k_spring, "force/diameter", positive, "constant of every spring"},
       {"grains", &M::grains, "", from_to(1, 1e6), "coarse model: number of k-means grains"},
       {"kmeans_seed", &M::kmeans_seed, "", non_negative, "coarse model: k-means++ seed"},
       {"b_weight", &M::b_weight, "", non_negative,
        "coarse model: weight of the B-factor against position in the clustering"},
       {"contact_angstrom", &M::contact_angstrom, "Angstrom", positive,
        "coarse model: grains with atoms this close are joined by a spring"}}};
  return table;
}

ObjectNodes add_atomic_model(System& system, const Molecule& m, const MoleculeModelParams& p,
                             Vec3d centre, std::uint32_t object_id) {
  check_ranges(p, "molecule: ");
  const Vec3d c = centroid(m);
  std::vector<Vec3d> points;
  for (const Atom& a : m.atoms)
    points.push_back(centre + (a.position - c) * (1.0 / p.angstrom_per_unit));
  // The spring compound at atomic scale: an elastic network.
  ObjectNodes obj = add_spring_compound(system, points, p.cutoff_angstrom / p.angstrom_per_unit,
                                        p.k_spring, 0.5, object_id);
  for (std::size_t i = 0; i < m.atoms.size(); ++i) {
    system.nodes.radius[obj.particles[i]] = van_der_waals_radius(m.atoms[i].element) /
                                            p.angstrom_per_unit;
    const Atom& a = m.atoms[i];
    obj.b_factor.push_back(a.b_factor);
    obj.atom_names.push_back({a.element, a.name, a.residue, a.chain});
    obj.residue_numbers.push_back(a.sequence);
  }
  return obj;
}

CoarseModel coarse_grain(const Molecule& m, const MoleculeModelParams& p) {
  // Features: positions in Angstrom, B scaled so that its spread equals the positional one
  // (times b_weight).
  const Vec3d c = centroid(m);
  double pos_var = 0, b_mean = 0, b_var = 0;
  for (const Atom& a : m.atoms) {
    const Vec3d d = a.position - c;
    pos_var += dot(d, d) / (3.0 * double(m.atoms.size()));
    b_mean += a.b_factor / double(m.atoms.size());
  }
  for (const Atom& a : m.atoms)
    b_var += (a.b_factor - b_mean) * (a.b_factor - b_mean) / double(m.atoms.size());
  const double b_scale = b_var > 0 ? p.b_weight * std::sqrt(pos_var / b_var) : 0;
  std::vector<Feature> features;
  for (const Atom& a : m.atoms)
    features.push_back({a.position.x, a.position.y, a.position.z, a.b_factor * b_scale});
  const KMeansResult km = kmeans(features, p.grains, p.kmeans_seed);

  CoarseModel model;
  model.grain_of_atom = km.label;
  model.grains.assign(p.grains, {});
  for (std::size_t i = 0; i < m.atoms.size(); ++i) {
    Grain& g = model.grains[km.label[i]];
    if (!g.atoms++) g.chain = m.atoms[i].chain;
    g.centre += m.atoms[i].position;
    g.mean_b += m.atoms[i].b_factor;
  }
  for (Grain& g : model.grains)
    if (g.atoms) g.centre = g.centre * (1.0 / double(g.atoms)), g.mean_b /= double(g.atoms);
  std::vector<double> gyration(p.grains, 0);
  for (std::size_t i = 0; i < m.atoms.size(); ++i) {
    const Vec3d d = m.atoms[i].position - model.grains[km.label[i]].centre;
    gyration[km.label[i]] += dot(d, d);
  }
  for (std::uint32_t g = 0; g < p.grains; ++g)
    if (model.grains[g].atoms)
      model.grains[g].radius = std::sqrt(5.0 / 3.0 * gyration[g] / double(model.grains[g].atoms));
  // Touching grains: some pair of their atoms within the contact distance.
  std::vector<std::vector<char>> touch(p.grains, std::vector<char>(p.grains, 0));
  const double c2 = p.contact_angstrom * p.contact_angstrom;
  std::vector<Vec3d> positions;
  for (const Atom& a : m.atoms) positions.push_back(a.position);
  for_each_candidate_pair(positions, p.contact_angstrom, [&](std::uint32_t i, std::uint32_t j) {
    const std::uint32_t a = km.label[i], b = km.label[j];
    if (a == b || touch[a][b]) return;
    const Vec3d d = m.atoms[i].position - m.atoms[j].position;
    if (dot(d, d) < c2) touch[a][b] = touch[b][a] = 1;
  });
  for (std::uint32_t a = 0; a < p.grains; ++a)
    for (std::uint32_t b = a + 1; b < p.grains; ++b)
      if (touch[a][b]) model.contacts.push_back({a, b});
  return model;
}

ObjectNodes add_coarse_model(System& system, const CoarseModel& model, const MoleculeModelParams& p,
                             Vec3d centre, std::uint32_t object_id) {
  Vec3d c{};
  std::size_t atoms = 0;
  for (const Grain& g : model.grains) c += g.centre * double(g.atoms), atoms += g.atoms;
  c = c * (1.0 / double(atoms));
  ObjectNodes obj;
  obj.id = object_id;
  obj.first_spring = system.springs.size();
  for (const Grain& g : model.grains) {
    obj.particles.push_back(
        system.nodes.add(NodeKind::particle, centre + (g.centre - c) * (1.0 / p.angstrom_per_unit),
                         std::max(g.radius, 1.0) / p.angstrom_per_unit, object_id));
    obj.b_factor.push_back(g.mean_b);
    // A grain is named by its number (as a residue of its own) and its first atom's chain.
    obj.atom_names.push_back({particle_element, "CG", "GRN", g.chain});
    obj.residue_numbers.push_back(std::int32_t(obj.particles.size()));
  }
  for (const auto& [a, b] : model.contacts)
    system.add_spring(obj.particles[a], obj.particles[b], p.k_spring, SpringRole::generic);
  obj.spring_count = system.springs.size() - obj.first_spring;
  return obj;
}

}  // namespace tsg
