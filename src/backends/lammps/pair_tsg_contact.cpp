#include "backends/lammps/pair_tsg_contact.h"

#include <utility>

#include "atom.h"
#include "core/physics.h"
#include "memory.h"
#include "neigh_list.h"
#include "update.h"

namespace tsg::lammps {

PairTsgContact::PairTsgContact(LAMMPS_NS::LAMMPS* lmp) : Pair(lmp) {
  single_enable = 0;
  restartinfo = 0;
  one_coeff = 1;
  no_virial_fdotr_compute = 1;
}

PairTsgContact::~PairTsgContact() {
  if (allocated) {
    memory->destroy(setflag);
    memory->destroy(cutsq);
  }
}

void PairTsgContact::set_classes(std::vector<AtomClass> classes) {
  classes_ = std::move(classes);
  strength_.assign(classes_.size() * classes_.size(), 0.0);
}

void PairTsgContact::set_environment(double collision_strength, double cap) {
  const std::size_t n = classes_.size();
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = 0; b < n; ++b)
      strength_[a * n + b] = pair_strength(collision_strength, classes_[a].contact_scale,
                                           classes_[b].contact_scale);
  cap_ = cap;
}

void PairTsgContact::take_counts(std::uint64_t& contacts, std::uint64_t& capped) {
  contacts = std::exchange(contacts_, 0);
  capped = std::exchange(capped_, 0);
}

double PairTsgContact::touch(int i, int j) const {
  const AtomClass& a = classes_[i - 1];
  const AtomClass& b = classes_[j - 1];
  if (!a.particle || !b.particle || (a.fixed && b.fixed)) return 0;
  return a.radius + b.radius;
}

void PairTsgContact::compute(int eflag, int vflag) {
  ev_init(eflag, vflag);
  double** x = atom->x;
  double** f = atom->f;
  const int* type = atom->type;
  const LAMMPS_NS::tagint* tag = atom->tag;
  const int nlocal = atom->nlocal;
  const std::size_t n = classes_.size();
  const bool counting = !update->setupflag;
  for (int ii = 0; ii < list->inum; ++ii) {
    const int i = list->ilist[ii];
    const Vec3d xi{x[i][0], x[i][1], x[i][2]};
    const int* neighbours = list->firstneigh[i];
    for (int jj = 0; jj < list->numneigh[i]; ++jj) {
      const int j = neighbours[jj] & NEIGHMASK;
      const double t = touch(type[i], type[j]);
      if (t == 0) continue;  // only coincident atoms of such a pair are listed
      bool touching = false, capped = false;
      const Vec3d fij = contact_force(xi, Vec3d{x[j][0], x[j][1], x[j][2]},
                                      std::uint32_t(tag[i] - 1), std::uint32_t(tag[j] - 1), t,
                                      strength_[std::size_t(type[i] - 1) * n + type[j] - 1], cap_,
                                      touching, capped);
      if (!touching) continue;
      f[i][0] += fij.x;
      f[i][1] += fij.y;
      f[i][2] += fij.z;
      if (j < nlocal) {
        f[j][0] -= fij.x;
        f[j][1] -= fij.y;
        f[j][2] -= fij.z;
      }
      if (counting && (j < nlocal || tag[i] < tag[j])) {
        ++contacts_;
        capped_ += capped;
      }
    }
  }
}

void PairTsgContact::allocate() {
  allocated = 1;
  const int n = atom->ntypes;
  memory->create(setflag, n + 1, n + 1, "pair:setflag");
  memory->create(cutsq, n + 1, n + 1, "pair:cutsq");
}

void PairTsgContact::settings(int, char**) {}

// `pair_coeff * *`: every type pair, from the classes.
void PairTsgContact::coeff(int, char**) {
  if (!allocated) allocate();
  for (int i = 0; i <= atom->ntypes; ++i)
    for (int j = 0; j <= atom->ntypes; ++j) setflag[i][j] = i > 0 && j > 0;
}

double PairTsgContact::init_one(int i, int j) { return touch(i, j); }

}  // namespace tsg::lammps
