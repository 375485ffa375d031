// Bond style tsg/spring: every spring as a bond of its kind's type t (spring_types.h), whose
// rest length and constants change in place. A spring pulls its end of lower node id with k_low
// and the other with k_high (the thesis's k_ap != k_pa: the two ends' forces are not equal and
// opposite), both from one length (core/physics.h's spring_forces). Needs `newton off` (each
// rank adds the force on its own atoms; a bond with a ghost end is listed on both ranks).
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
  // LAMMPS's per-bond queries (compute bond/local): a reciprocal spring of the mean constant.
  double single(int type, double rsq, int i, int j, double& fforce) override;

 private:
  std::vector<double> rest_, k_low_, k_high_;  // per bond type - 1
  bool enabled_ = true;
};

}  // namespace tsg::lammps
