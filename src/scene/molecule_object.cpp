// [[object]] type = "molecule": a PDB / mmCIF file as an atomic elastic network or as
// coarse-grained k-means grains (docs/molecules.md). The file is read, and the grains found,
// when the scene is built.
#include <filesystem>

#include "molecule/molecule_model.h"
#include "scene/key_docs.h"
#include "scene/object_types.h"

namespace tsg {

struct MoleculeSource {
  std::string file;
  std::string model = "atomic";
};
template <>
const ParameterTable<MoleculeSource>& parameters<MoleculeSource>() {
  static const ParameterTable<MoleculeSource> table{
      "object: molecule",
      {{"file",
        &MoleculeSource::file,
        "",
        any_finite,
        "PDB or mmCIF, plain or gzipped, relative to the scene file",
        {},
        true},
       {"model",
        &MoleculeSource::model,
        "",
        any_finite,
        "atomic (a particle per atom) or coarse (k-means grains)",
        {"atomic", "coarse"}}}};
  return table;
}

namespace {

class MoleculeBuilder : public ObjectBuilder {
 public:
  MoleculeBuilder(const Table& t, const SceneContext& c) : t_(t) {
    read_fields(t, source_);
    read_fields(t, read_);
    // One length unit: the scene's when its units have a length (the molecule preset: 3.4 A).
    if (c.units.diameter_m != 1) params_.angstrom_per_unit = c.units.diameter_m * 1e10;
    read_fields(t, params_);
    file_ = source_.file;
    if (file_.is_relative()) file_ = std::filesystem::path(c.file).parent_path() / file_;
  }

  void prepare(const SceneProgress& progress) override {
    try {
      molecule_ = read_molecule(file_.string(), read_);
    } catch (const ParameterError& e) {
      t_.fail_key("file", e.what());
    }
    if (source_.model != "coarse") return;
    if (progress)
      progress(t_.where + ": k-means, " + std::to_string(params_.grains) + " grains of " +
               std::to_string(molecule_.atoms.size()) + " atoms");
    t_.checked([&] { coarse_ = coarse_grain(molecule_, params_); });
  }

  ObjectNodes build(System& s, const Pose& pose, std::uint32_t id) const override {
    return source_.model == "coarse" ? add_coarse_model(s, coarse_, params_, pose.origin, id)
                                     : add_atomic_model(s, molecule_, params_, pose.origin, id);
  }
  double length() const override { return 0; }
  double max_radius() const override {
    double r = 0;
    System scratch;
    const ObjectNodes obj = build(scratch, {}, 0);
    for (std::uint32_t n : obj.particles) r = std::max(r, scratch.nodes.radius[n]);
    return r;
  }
  bool has_own_b_factors() const override { return true; }

 private:
  Table t_;
  MoleculeSource source_;
  ReadOptions read_;
  MoleculeModelParams params_;
  std::filesystem::path file_;
  Molecule molecule_;
  CoarseModel coarse_;
};

}  // namespace

ObjectType molecule_object_type() {
  return {"molecule",
          "a PDB / mmCIF structure: atomic elastic network or coarse-grained grains",
          keys_of<MoleculeSource, ReadOptions, MoleculeModelParams>,
          {{"k", "'grains' (the number of k-means grains; 'k_spring' is the spring constant)"},
           {"seed", "'kmeans_seed'"},
           {"cutoff", "'cutoff_angstrom' (in Angstrom)"}},
          [](const Table& t, const SceneContext& c) -> std::unique_ptr<ObjectBuilder> {
            return std::make_unique<MoleculeBuilder>(t, c);
          },
          key_rows<MoleculeSource, ReadOptions, MoleculeModelParams>};
}

}  // namespace tsg
