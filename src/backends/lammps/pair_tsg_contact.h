// Pair style tsg/contact: the contacts of docs/model.md (the shifted WCA form of
// core/physics.h's contact_force, capped) between particles, with the global node ids for the
// tie-break of coincident centres. A type pair whose touch distance is 0 (an anchor, or two fixed
// nodes) has no cut-off, so LAMMPS lists none of its pairs. Needs `newton off`: a pair with a
// ghost is computed by both ranks, each adding the force on its own atom.
#pragma once

#include <cstdint>
#include <vector>

#include "pair.h"

namespace tsg::lammps {

// What one atom type is (docs/model.md's node classes).
struct AtomClass {
  double radius = 0;
  double contact_scale = 1;
  bool particle = true;
  bool fixed = false;
};

class PairTsgContact final : public LAMMPS_NS::Pair {
 public:
  explicit PairTsgContact(LAMMPS_NS::LAMMPS* lmp);
  ~PairTsgContact() override;

  void set_classes(std::vector<AtomClass> classes);  // index: atom type - 1
  void set_environment(double collision_strength, double cap);
  // Touching pairs (each counted once over the ranks, by the rank of the lower id or the one
  // owning both) and of those the capped ones, since the last call; not in a run's setup.
  void take_counts(std::uint64_t& contacts, std::uint64_t& capped);

  void compute(int eflag, int vflag) override;
  void settings(int narg, char** arg) override;
  void coeff(int narg, char** arg) override;
  double init_one(int i, int j) override;

 private:
  void allocate();
  double touch(int i, int j) const;  // 1-based types

  std::vector<AtomClass> classes_;
  std::vector<double> strength_;  // per type pair, row-major over 0-based types
  double cap_ = 0;
  std::uint64_t contacts_ = 0, capped_ = 0;
};

}  // namespace tsg::lammps
