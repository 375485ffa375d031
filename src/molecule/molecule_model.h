// Particle models of a molecule (SPEC section 6): an atomic model (one particle per atom, an
// elastic network of springs to neighbours within a cut-off) and a coarse-grained model (k-means
// grains over position and B-factor, one particle per grain, springs between touching grains).
// Units: one length unit = `angstrom_per_unit` Angstrom (default 3.4, the van der Waals
// diameter of carbon); every particle has the engine's unit mass.
#pragma once

#include <cstdint>
#include <vector>

#include "core/parameters.h"
#include "core/system.h"
#include "model/object.h"
#include "molecule/structure.h"

namespace tsg {

// The parameters of both models (docs/molecules.md); the atomic model uses angstrom_per_unit,
// cutoff_angstrom and k_spring, the coarse-grained one all but cutoff_angstrom.
struct MoleculeModelParams {
  double angstrom_per_unit = 3.4;  // one length unit (the van der Waals diameter of carbon)
  double cutoff_angstrom = 5.0;    // atomic: springs to every atom closer than this
  double k_spring = 0.05;          // of every spring, at both ends
  std::uint32_t grains = 6;        // coarse: k-means clusters
  std::uint64_t kmeans_seed = 1;
  double b_weight = 1.0;          // 1: B spread counts as much as the positional spread
  double contact_angstrom = 4.0;  // grains with atoms this close are joined by a spring
};
template <>
const ParameterTable<MoleculeModelParams>& parameters<MoleculeModelParams>();

// Centred on `centre` (scene units); each particle's radius is its atom's van der Waals radius
// in units, its b_factor the atom's.
ObjectNodes add_atomic_model(System& system, const Molecule& m, const MoleculeModelParams& p,
                             Vec3d centre, std::uint32_t object_id);

struct Grain {
  std::size_t atoms = 0;
  Vec3d centre;       // Angstrom
  double radius = 0;  // Angstrom: sqrt(5/3) x radius of gyration (a uniform sphere's)
  double mean_b = 0;  // mean B-factor of its atoms
  std::string chain;  // its first atom's
};

struct CoarseModel {
  std::vector<Grain> grains;
  std::vector<std::uint32_t> grain_of_atom;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> contacts;  // touching grains
};

// Throws ParameterError for no grains or more grains than atoms.
CoarseModel coarse_grain(const Molecule& m, const MoleculeModelParams& p);

ObjectNodes add_coarse_model(System& system, const CoarseModel& model, const MoleculeModelParams& p,
                             Vec3d centre, std::uint32_t object_id);

}  // namespace tsg
