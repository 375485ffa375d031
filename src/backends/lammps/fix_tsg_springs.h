// Fix tsg/springs: the non-reciprocal part of every spring (the thesis's k_ap != k_pa). A spring
// of constants k_low at its end of lower node id and k_high at the other is a LAMMPS bond of its
// kind's type (spring_types.h): bond style tsg/spring carries the symmetric part (k_low +
// k_high) / 2, and this fix adds the rest, (k_low - k_high) / 2 along low -> high on both ends
// (core/physics.h's spring_force), after the bonds (post_force). Needs `newton off`: a bond with
// a ghost end is listed on both ranks, each adding the force on its own atom.
#pragma once

#include <cstdint>
#include <vector>

#include "backends/lammps/spring_types.h"
#include "fix.h"

namespace tsg::lammps {

class FixTsgSprings final : public LAMMPS_NS::Fix {
 public:
  FixTsgSprings(LAMMPS_NS::LAMMPS* lmp, int narg, char** arg);
  int setmask() override;
  void post_force(int vflag) override;

  void set_classes(const std::vector<SpringClass>& classes);  // per bond type - 1
  // Off in the overdamped dynamics, whose step sums the springs itself.
  void set_enabled(bool on) { enabled_ = on; }

 private:
  bool enabled_ = true;
  std::vector<double> rest_, k_;  // per bond type - 1: rest length and (k_low - k_high) / 2
};

}  // namespace tsg::lammps
