#include "backends/lammps/fix_tsg_update.h"

#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "atom.h"
#include "core/physics.h"
#include "timer.h"
#include "update.h"

namespace tsg::lammps {

FixTsgUpdate::FixTsgUpdate(LAMMPS_NS::LAMMPS* lmp, int narg, char** arg) : Fix(lmp, narg, arg) {
  time_integrate = 1;
}

int FixTsgUpdate::setmask() { return LAMMPS_NS::FixConst::FINAL_INTEGRATE; }

void FixTsgUpdate::set_fixed(const std::vector<std::uint8_t>& fixed) {
  fixed_slot_.assign(fixed.size(), not_fixed);
  std::uint32_t slots = 0;
  for (std::size_t i = 0; i < fixed.size(); ++i)
    if (fixed[i]) fixed_slot_[i] = slots++;
  reactions_.assign(slots, {});
}

void FixTsgUpdate::set_external(const ExternalForces& external) {
  external_ = external;
  trap_order_.resize(external_.traps.size());
  std::iota(trap_order_.begin(), trap_order_.end(), 0u);
  std::stable_sort(trap_order_.begin(), trap_order_.end(), [&](std::uint32_t p, std::uint32_t q) {
    return external_.traps[p].node < external_.traps[q].node;
  });
}

void FixTsgUpdate::start(const CycleConstants<double>& constants, std::uint64_t first_cycle) {
  constants_ = constants;
  first_cycle_ = first_cycle;
  first_step_ = update->ntimestep;
  bad_node_ = RunStatus::no_node;
  std::fill(reactions_.begin(), reactions_.end(), Vec3d{});
}

std::vector<Vec3d> FixTsgUpdate::reactions() const {
  std::vector<Vec3d> sum(reactions_.size());
  static_assert(sizeof(Vec3d) == 3 * sizeof(double));
  MPI_Allreduce(reactions_.data(), sum.data(), int(3 * sum.size()), MPI_DOUBLE, MPI_SUM, world);
  return sum;
}

// The traps on `node`, summed in the order they were given (as the reference sums them).
Vec3d FixTsgUpdate::traps(std::uint32_t node, Vec3d x) const {
  Vec3d sum{};
  auto t = std::lower_bound(
      trap_order_.begin(), trap_order_.end(), node,
      [&](std::uint32_t p, std::uint32_t n) { return external_.traps[p].node < n; });
  for (; t != trap_order_.end() && external_.traps[*t].node == node; ++t)
    sum += trap_force(x, external_.traps[*t].target, external_.traps[*t].stiffness);
  return sum;
}

void FixTsgUpdate::final_integrate() {
  if (bad_node_ != RunStatus::no_node)
    return;  // stopping: the state stays as the bad cycle left it
  const std::uint64_t cycle = first_cycle_ + std::uint64_t(update->ntimestep - first_step_ - 1);
  double** x = atom->x;
  double** v = atom->v;
  double** f = atom->f;
  const LAMMPS_NS::tagint* tag = atom->tag;
  const CycleConstants<double>& c = constants_;
  const bool has_external = !external_.force.empty();
  std::uint32_t bad = RunStatus::no_node;
  for (int i = 0; i < atom->nlocal; ++i) {
    const std::uint32_t node = std::uint32_t(tag[i] - 1);
    Vec3d xi{x[i][0], x[i][1], x[i][2]}, vi{v[i][0], v[i][1], v[i][2]};
    const std::uint32_t slot = fixed_slot_[node];
    step_node(xi, vi, Vec3d{f[i][0], f[i][1], f[i][2]},
              slot == not_fixed ? nullptr : &reactions_[slot], c.keep, [&](Vec3d& fi) {
                add_outside(
                    fi, traps(node, xi), c.gravity, has_external,
                    [&] { return external_.force[node]; }, c.kick > 0,
                    [&] { return brownian_kick(c.seed, node, cycle, c.kick); });
              });
    x[i][0] = xi.x, x[i][1] = xi.y, x[i][2] = xi.z;
    v[i][0] = vi.x, v[i][1] = vi.y, v[i][2] = vi.z;
    const bool runaway_x = std::max({std::abs(xi.x), std::abs(xi.y), std::abs(xi.z)}) > runaway;
    if (!(is_finite(xi) && is_finite(vi)) || runaway_x) bad = std::min(bad, node);
  }
  static_assert(sizeof(std::uint32_t) == sizeof(unsigned));
  MPI_Allreduce(&bad, &bad_node_, 1, MPI_UNSIGNED, MPI_MIN, world);
  if (bad_node_ != RunStatus::no_node) timer->force_timeout();
}

}  // namespace tsg::lammps
