// Bond style tsg/spring: the symmetric part of every spring, a harmonic (Hooke) bond of constant
// (k_a + k_b) / 2 (core/physics.h's spring_force, equal and opposite on the two ends). Bond type
// t is a kind of spring (spring_types.h), whose rest length and constants change in place.
// fix tsg/springs adds the non-reciprocal rest. Needs `newton off` (each rank adds the force on
// its own atoms).
#pragma once

#include <vector>

#include "backends/lammps/spring_types.h"
#include "bond.h"

namespace tsg::lammps {

class BondTsgSpring final : public LAMMPS_NS::Bond {
 public:
  explicit BondTsgSpring(LAMMPS_NS::LAMMPS* lmp);
  ~BondTsgSpring() override;

  void set_classes(const std::vector<SpringClass>& classes);  // per bond type - 1
  // Off in the overdamped dynamics, whose step sums the springs itself.
  void set_enabled(bool on) { enabled_ = on; }

  void compute(int eflag, int vflag) override;
  void coeff(int narg, char** arg) override;
  double equilibrium_distance(int type) override;
  void write_restart(FILE*) override {}
  void read_restart(FILE*) override {}
  double single(int type, double rsq, int i, int j, double& fforce) override;

 private:
  std::vector<double> rest_, k_;  // per bond type - 1
  bool enabled_ = true;
};

}  // namespace tsg::lammps
