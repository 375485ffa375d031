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

void FixTsgUpdate::load_step(const System& system) {
  step_ = std::make_unique<OverdampedStep>();
  step_->load(system);
  update_springs(system.springs);
  all_x_.assign(system.nodes.size(), {});
  all_f_.assign(system.nodes.size(), {});
  all_dx_.assign(system.nodes.size(), {});
}

void FixTsgUpdate::update_springs(const std::vector<Spring>& springs) {
  if (!step_) return;
  step_->update_springs(springs);
  fixed_springs_.clear();
  for (const Spring& s : springs)
    if (fixed_slot_[s.a] != not_fixed || fixed_slot_[s.b] != not_fixed) fixed_springs_.push_back(s);
}

void FixTsgUpdate::start(const CycleConstants<double>& constants, std::uint64_t first_cycle,
                         const OverdampedConstants* step) {
  overdamped_ = step != nullptr;
  if (step) step_constants_ = *step;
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

// Each rank's atoms go to rank 0 as (node, x, f): a free atom's explicit force (its contacts,
// with the forces from outside but no kick: the step draws the thermal forces itself), a fixed
// atom's position. Rank 0 adds the springs' forces on the fixed nodes to their reactions,
// solves, and returns the displacements in the order it was sent the atoms. Then each rank
// moves its atoms: a free one by its displacement (its velocity is that), a fixed one by its
// kinematic velocity, its contacts added to its reaction.
std::uint32_t FixTsgUpdate::overdamped_step(std::uint64_t cycle) {
  double** x = atom->x;
  double** v = atom->v;
  double** f = atom->f;
  const LAMMPS_NS::tagint* tag = atom->tag;
  const int nlocal = atom->nlocal;
  const CycleConstants<double>& c = constants_;
  const bool has_external = !external_.force.empty();
  std::vector<double> sent;
  sent.reserve(7 * std::size_t(nlocal));
  for (int i = 0; i < nlocal; ++i) {
    const std::uint32_t node = std::uint32_t(tag[i] - 1);
    const Vec3d xi{x[i][0], x[i][1], x[i][2]};
    Vec3d fi{f[i][0], f[i][1], f[i][2]};
    if (fixed_slot_[node] == not_fixed)
      add_outside(
          fi, traps(node, xi), c.gravity, has_external, [&] { return external_.force[node]; },
          false, [] { return Vec3d{}; });
    sent.insert(sent.end(), {double(node), xi.x, xi.y, xi.z, fi.x, fi.y, fi.z});
  }
  int ranks = 1, rank = 0;
  MPI_Comm_size(world, &ranks);
  MPI_Comm_rank(world, &rank);
  const int count = 7 * nlocal;
  const auto n_ranks = std::size_t(ranks);
  std::vector<int> counts(n_ranks), offsets(n_ranks, 0);
  MPI_Gather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, world);
  std::vector<double> all;
  if (rank == 0) {
    for (std::size_t r = 1; r < counts.size(); ++r) offsets[r] = offsets[r - 1] + counts[r - 1];
    all.resize(std::size_t(offsets.back() + counts.back()));
  }
  MPI_Gatherv(sent.data(), count, MPI_DOUBLE, all.data(), counts.data(), offsets.data(), MPI_DOUBLE,
              0, world);
  std::uint32_t bad = RunStatus::no_node;
  std::vector<double> back;  // 3 per atom, in the order received
  if (rank == 0) {
    for (std::size_t k = 0; k < all.size(); k += 7) {
      const auto node = std::size_t(all[k]);
      all_x_[node] = {all[k + 1], all[k + 2], all[k + 3]};
      all_f_[node] = {all[k + 4], all[k + 5], all[k + 6]};
    }
    for (const Spring& s : fixed_springs_) {  // at the cycle's start, as the reference sums them
      if (fixed_slot_[s.a] != not_fixed)
        reactions_[fixed_slot_[s.a]] += spring_force(all_x_[s.a], all_x_[s.b], s.rest, s.k_a);
      if (fixed_slot_[s.b] != not_fixed)
        reactions_[fixed_slot_[s.b]] += spring_force(all_x_[s.b], all_x_[s.a], s.rest, s.k_b);
    }
    bad = step_->step(step_constants_, cycle, all_x_, all_f_, all_dx_);
    back.reserve(all.size() / 7 * 3);
    for (std::size_t k = 0; k < all.size(); k += 7) {
      const Vec3d d = all_dx_[std::size_t(all[k])];
      back.insert(back.end(), {d.x, d.y, d.z});
    }
    for (std::size_t r = 0; r < counts.size(); ++r)
      counts[r] = counts[r] / 7 * 3, offsets[r] = offsets[r] / 7 * 3;
  }
  std::vector<double> mine(3 * std::size_t(nlocal));
  MPI_Scatterv(back.data(), counts.data(), offsets.data(), MPI_DOUBLE, mine.data(), 3 * nlocal,
               MPI_DOUBLE, 0, world);
  for (int i = 0; i < nlocal; ++i) {
    const std::uint32_t node = std::uint32_t(tag[i] - 1);
    Vec3d xi{x[i][0], x[i][1], x[i][2]}, vi{v[i][0], v[i][1], v[i][2]};
    const std::uint32_t slot = fixed_slot_[node];
    if (slot == not_fixed) {
      const std::size_t k = 3 * std::size_t(i);
      vi = {mine[k], mine[k + 1], mine[k + 2]};
      xi += vi;
    } else {
      step_node(xi, vi, Vec3d{f[i][0], f[i][1], f[i][2]}, &reactions_[slot], c.keep, [](Vec3d&) {});
    }
    x[i][0] = xi.x, x[i][1] = xi.y, x[i][2] = xi.z;
    v[i][0] = vi.x, v[i][1] = vi.y, v[i][2] = vi.z;
    const bool runaway_x = std::max({std::abs(xi.x), std::abs(xi.y), std::abs(xi.z)}) > runaway;
    if (!(is_finite(xi) && is_finite(vi)) || runaway_x) bad = std::min(bad, node);
  }
  return bad;
}

void FixTsgUpdate::final_integrate() {
  if (bad_node_ != RunStatus::no_node)
    return;  // stopping: the state stays as the bad cycle left it
  const std::uint64_t cycle = first_cycle_ + std::uint64_t(update->ntimestep - first_step_ - 1);
  if (overdamped_) {
    const std::uint32_t bad = overdamped_step(cycle);
    MPI_Allreduce(&bad, &bad_node_, 1, MPI_UNSIGNED, MPI_MIN, world);
    if (bad_node_ != RunStatus::no_node) timer->force_timeout();
    return;
  }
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
