#include "backends/lammps/bond_tsg_spring.h"

#include <cmath>

#include "atom.h"
#include "core/physics.h"
#include "memory.h"
#include "neighbor.h"

namespace tsg::lammps {

BondTsgSpring::BondTsgSpring(LAMMPS_NS::LAMMPS* lmp) : Bond(lmp) { writedata = 0; }

BondTsgSpring::~BondTsgSpring() {
  if (allocated) memory->destroy(setflag);
}

void BondTsgSpring::set_classes(const std::vector<SpringClass>& classes) {
  rest_.resize(classes.size());
  k_low_.resize(classes.size());
  k_high_.resize(classes.size());
  for (std::size_t t = 0; t < classes.size(); ++t) {
    rest_[t] = classes[t].rest;
    k_low_[t] = classes[t].k_low;
    k_high_[t] = classes[t].k_high;
  }
}

void BondTsgSpring::compute(int eflag, int vflag) {
  ev_init(eflag, vflag);
  if (!enabled_) return;
  double** x = atom->x;
  double** f = atom->f;
  const LAMMPS_NS::tagint* tag = atom->tag;
  const int nlocal = atom->nlocal;
  for (int n = 0; n < neighbor->nbondlist; ++n) {
    const int* bond = neighbor->bondlist[n];
    // The bond list names the ends in the order the rank found them: the lower id first.
    const bool in_order = tag[bond[0]] < tag[bond[1]];
    const int a = in_order ? bond[0] : bond[1], b = in_order ? bond[1] : bond[0];
    const std::size_t s = std::size_t(bond[2] - 1);
    const SpringEnds<double> e = spring_forces(Vec3d{x[a][0], x[a][1], x[a][2]},
                                               Vec3d{x[b][0], x[b][1], x[b][2]}, rest_[s],
                                               k_low_[s], k_high_[s]);
    if (a < nlocal) {
      f[a][0] += e.on_a.x;
      f[a][1] += e.on_a.y;
      f[a][2] += e.on_a.z;
    }
    if (b < nlocal) {
      f[b][0] += e.on_b.x;
      f[b][1] += e.on_b.y;
      f[b][2] += e.on_b.z;
    }
  }
}

// `bond_coeff *`: every type, from set_classes.
void BondTsgSpring::coeff(int, char**) {
  if (!allocated) {
    allocated = 1;
    memory->create(setflag, atom->nbondtypes + 1, "bond:setflag");
  }
  for (int t = 0; t <= atom->nbondtypes; ++t) setflag[t] = t > 0;
}

double BondTsgSpring::equilibrium_distance(int type) { return rest_[std::size_t(type - 1)]; }

double BondTsgSpring::single(int type, double rsq, int, int, double& fforce) {
  const auto t = std::size_t(type - 1);
  const double r = std::sqrt(rsq), k = 0.5 * (k_low_[t] + k_high_[t]), rest = rest_[t];
  fforce = r > 0 ? -k * (r - rest) / r : 0;
  return 0.5 * k * (r - rest) * (r - rest);
}

}  // namespace tsg::lammps
