#include "backends/lammps/fix_tsg_springs.h"

#include "atom.h"
#include "core/physics.h"
#include "force.h"
#include "neighbor.h"

namespace tsg::lammps {

FixTsgSprings::FixTsgSprings(LAMMPS_NS::LAMMPS* lmp, int narg, char** arg) : Fix(lmp, narg, arg) {}

int FixTsgSprings::setmask() { return LAMMPS_NS::FixConst::POST_FORCE; }

void FixTsgSprings::set_springs(const std::vector<Spring>& springs) {
  end_a_.resize(springs.size());
  rest_.resize(springs.size());
  k_.resize(springs.size());
  for (std::size_t s = 0; s < springs.size(); ++s) {
    end_a_[s] = LAMMPS_NS::tagint(springs[s].a) + 1;
    rest_[s] = springs[s].rest;
    k_[s] = 0.5 * (springs[s].k_a - springs[s].k_b);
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
    // The bond list names the ends in the order the rank found them: put a first.
    const bool a_first = tag[bond[0]] == end_a_[s];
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
