#include "backends/lammps/fix_tsg_springs.h"

#include "atom.h"
#include "core/physics.h"
#include "force.h"
#include "neighbor.h"

namespace tsg::lammps {

FixTsgSprings::FixTsgSprings(LAMMPS_NS::LAMMPS* lmp, int narg, char** arg) : Fix(lmp, narg, arg) {}

int FixTsgSprings::setmask() { return LAMMPS_NS::FixConst::POST_FORCE; }

void FixTsgSprings::set_classes(const std::vector<SpringClass>& classes) {
  rest_.resize(classes.size());
  k_.resize(classes.size());
  for (std::size_t t = 0; t < classes.size(); ++t) {
    rest_[t] = classes[t].rest;
    k_[t] = 0.5 * (classes[t].k_low - classes[t].k_high);
  }
}

void FixTsgSprings::post_force(int) {
  if (!force->bond || !enabled_) return;  // no springs: LAMMPS builds no bond list
  double** x = atom->x;
  double** f = atom->f;
  const LAMMPS_NS::tagint* tag = atom->tag;
  const int nlocal = atom->nlocal;
  for (int n = 0; n < neighbor->nbondlist; ++n) {
    const int* bond = neighbor->bondlist[n];
    const std::size_t s = std::size_t(bond[2] - 1);
    if (k_[s] == 0) continue;
    // The bond list names the ends in the order the rank found them: the lower id first.
    const bool a_first = tag[bond[0]] < tag[bond[1]];
    const int a = a_first ? bond[0] : bond[1], b = a_first ? bond[1] : bond[0];
    const Vec3d fa = spring_force(Vec3d{x[a][0], x[a][1], x[a][2]},
                                  Vec3d{x[b][0], x[b][1], x[b][2]}, rest_[s], k_[s]);
    for (int end : {a, b}) {
      if (end >= nlocal) continue;
      f[end][0] += fa.x;
      f[end][1] += fa.y;
      f[end][2] += fa.z;
    }
  }
}

}  // namespace tsg::lammps
