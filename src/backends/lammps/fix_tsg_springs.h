// Fix tsg/springs: the non-reciprocal part of every spring (the thesis's k_ap != k_pa). A spring
// with constants k_a, k_b is LAMMPS bond type (its index + 1): bond style tsg/spring carries the
// symmetric part (k_a + k_b) / 2, and this fix adds the rest, (k_a - k_b) / 2 along a -> b on
// both ends (core/physics.h's spring_force), after the bonds (post_force). Needs `newton off`: a
// bond with a ghost end is listed on both ranks, each adding the force on its own atom.
#pragma once

#include <cstdint>
#include <vector>

#include "core/system.h"
#include "fix.h"

namespace tsg::lammps {

class FixTsgSprings final : public LAMMPS_NS::Fix {
 public:
  FixTsgSprings(LAMMPS_NS::LAMMPS* lmp, int narg, char** arg);
  int setmask() override;
  void post_force(int vflag) override;

  void set_springs(const std::vector<Spring>& springs);
  // Off in the overdamped dynamics, whose step sums the springs itself.
  void set_enabled(bool on) { enabled_ = on; }

 private:
  bool enabled_ = true;
  std::vector<LAMMPS_NS::tagint> end_a_;  // per bond type - 1: the atom id of end a
  std::vector<double> rest_, k_;          // and its rest length and (k_a - k_b) / 2
};

}  // namespace tsg::lammps
