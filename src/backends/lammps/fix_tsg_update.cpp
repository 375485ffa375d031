#include "backends/lammps/fix_tsg_update.h"

#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "atom.h"
#include "core/physics.h"
#include "timer.h"
#include "update.h"

namespace tsg::lammps {
namespace {

// Where `value` is in an increasing vector, or RunStatus::no_node where it is not.
std::uint32_t index_in(const std::vector<std::uint32_t>& increasing, std::uint32_t value) {
  const auto it = std::lower_bound(increasing.begin(), increasing.end(), value);
  return it != increasing.end() && *it == value ? std::uint32_t(it - increasing.begin())
                                                : RunStatus::no_node;
}

// The values in out[r] to rank r, from every rank to every rank: `send` gets them in rank
// order, `a` the counts and offsets both ways, `received` what the ranks sent this one.
template <class T>
void all_to_all(const std::vector<std::vector<T>>& out, std::vector<T>& send,
                std::vector<T>& received, AllToAll& a, MPI_Datatype type, MPI_Comm comm) {
  const std::size_t n_ranks = out.size();
  a.send_counts.assign(n_ranks, 0);
  a.send_offsets.assign(n_ranks, 0);
  a.receive_counts.assign(n_ranks, 0);
  a.receive_offsets.assign(n_ranks, 0);
  send.clear();
  for (std::size_t r = 0; r < n_ranks; ++r) {
    a.send_counts[r] = int(out[r].size());
    if (r > 0) a.send_offsets[r] = a.send_offsets[r - 1] + a.send_counts[r - 1];
    send.insert(send.end(), out[r].begin(), out[r].end());
  }
  MPI_Alltoall(a.send_counts.data(), 1, MPI_INT, a.receive_counts.data(), 1, MPI_INT, comm);
  for (std::size_t r = 1; r < n_ranks; ++r)
    a.receive_offsets[r] = a.receive_offsets[r - 1] + a.receive_counts[r - 1];
  received.resize(std::size_t(a.receive_offsets.back() + a.receive_counts.back()));
  MPI_Alltoallv(send.data(), a.send_counts.data(), a.send_offsets.data(), type, received.data(),
                a.receive_counts.data(), a.receive_offsets.data(), type, comm);
}

}  // namespace

FixTsgUpdate::FixTsgUpdate(LAMMPS_NS::LAMMPS* lmp, int narg, char** arg) : Fix(lmp, narg, arg) {
  time_integrate = 1;
}

int FixTsgUpdate::setmask() { return LAMMPS_NS::FixConst::FINAL_INTEGRATE; }

void FixTsgUpdate::set_fixed(const std::vector<AtomClass>& types,
                             const std::vector<std::uint32_t>& fixed) {
  fixed_type_.clear();
  for (const AtomClass& t : types) fixed_type_.push_back(t.fixed);
  fixed_nodes_ = fixed;
  reactions_.assign(fixed.size(), {});
}

std::uint32_t FixTsgUpdate::slot(std::uint32_t node) const { return index_in(fixed_nodes_, node); }

void FixTsgUpdate::set_external(const OutsideForces& outside) {
  outside_ = outside;
  trap_order_.resize(outside_.traps.size());
  std::iota(trap_order_.begin(), trap_order_.end(), 0u);
  std::stable_sort(trap_order_.begin(), trap_order_.end(), [&](std::uint32_t p, std::uint32_t q) {
    return outside_.traps[p].node < outside_.traps[q].node;
  });
}

void FixTsgUpdate::load_step(const StepData& d) {
  networks_ = d.networks;
  owner_.clear();  // assigned at the first overdamped run
}

std::uint32_t FixTsgUpdate::held(std::uint32_t node) const { return index_in(nodes_, node); }

std::uint32_t FixTsgUpdate::network_of(int i) const {
  const LAMMPS_NS::tagint m = atom->molecule[i];
  return m > 0 ? std::uint32_t(m - 1) : no_component;
}

void FixTsgUpdate::retype(const std::vector<Retype>& retypes) {
  if (!step_) return;
  for (const Retype& r : retypes) {
    const auto it = std::lower_bound(
        held_springs_.begin(), held_springs_.end(), r.spring,
        [](const StepSpring& sp, std::uint32_t id) { return sp.id < id; });
    if (it != held_springs_.end() && it->id == r.spring) it->type = r.to;
  }
  step_->update_springs(held_springs());
  for (Reaction& r : reaction_springs_) r.spring = held_spring(held_springs_[r.held]);
}

Spring FixTsgUpdate::held_spring(const StepSpring& sp) const {
  Spring s = spring_of(sp.a, sp.b, classes_[std::size_t(sp.type - 1)]);
  s.a = held(sp.a), s.b = held(sp.b);
  return s;
}

std::vector<Spring> FixTsgUpdate::held_springs() const {
  std::vector<Spring> springs;
  springs.reserve(held_springs_.size());
  for (const StepSpring& sp : held_springs_) springs.push_back(held_spring(sp));
  return springs;
}

void FixTsgUpdate::assign_networks(const StepSource* source) {
  int rank = 0;
  MPI_Comm_rank(world, &rank);
  const auto networks = std::size_t(networks_);
  // Each network to the rank that holds most of its atoms now (the lowest of a tie), so that
  // most atoms stay where LAMMPS keeps them: the load then follows its spatial decomposition.
  struct Held {
    int atoms, rank;
  };
  std::vector<Held> mine(networks, Held{0, rank}), most(networks);
  for (int i = 0; i < atom->nlocal; ++i)
    if (const std::uint32_t p = network_of(i); p != no_component) ++mine[p].atoms;
  MPI_Allreduce(mine.data(), most.data(), int(mine.size()), MPI_2INT, MPI_MAXLOC, world);
  owner_.assign(networks, 0);
  for (std::size_t p = 0; p < networks; ++p) owner_[p] = most[p].rank;
  std::vector<StepShare> all;
  if (rank == 0) all = shares(*source);
  hold(deal(all, world));
  mark_held();
}

// Each rank asks the solving ranks of its free atoms for their indices there (by node id, a
// binary search among the held nodes, once per assignment) and keeps them with the atoms.
void FixTsgUpdate::mark_held() {
  int ranks = 1, flag = 0, cols = 0;
  MPI_Comm_size(world, &ranks);
  held_slot_ = atom->find_custom(held_property, flag, cols);
  if (held_slot_ < 0) throw std::logic_error("fix tsg/update: no per-atom i_tsg_held");
  const auto n_ranks = std::size_t(ranks);
  std::vector<std::vector<int>> ask(n_ranks), sent(n_ranks);
  for (int i = 0; i < atom->nlocal; ++i)
    if (const std::uint32_t p = network_of(i); p != no_component) {
      const auto to = std::size_t(owner_[p]);
      ask[to].push_back(int(atom->tag[i] - 1));
      sent[to].push_back(i);
    }
  std::vector<int> send, asked;
  AllToAll a;
  all_to_all(ask, send, asked, a, MPI_INT, world);
  for (int& node : asked) node = int(held(std::uint32_t(node)));
  std::vector<int> answer(send.size());
  MPI_Alltoallv(asked.data(), a.receive_counts.data(), a.receive_offsets.data(), MPI_INT,
                answer.data(), a.send_counts.data(), a.send_offsets.data(), MPI_INT, world);
  int* held_index = atom->ivector[held_slot_];
  for (std::size_t r = 0; r < n_ranks; ++r)
    for (std::size_t k = 0; k < sent[r].size(); ++k)
      held_index[sent[r][k]] = answer[std::size_t(a.send_offsets[r]) + k];
}

// A spring goes to the rank of its free end's network, or to rank 0 when both ends are fixed
// (for their reactions); a free node and its drag to the rank of its network.
std::vector<StepShare> FixTsgUpdate::shares(const StepSource& source) const {
  int ranks = 1;
  MPI_Comm_size(world, &ranks);
  std::vector<StepShare> out(std::size_t(ranks), StepShare{});
  const std::vector<std::uint32_t>& network = source.network;
  for (std::size_t s = 0; s < source.springs.size(); ++s) {
    const auto [a, b] = source.springs.ends(s);
    const std::uint32_t p = network[a] != no_component ? network[a] : network[b];
    const auto to = std::size_t(p == no_component ? 0 : owner_[p]);
    out[to].springs.push_back({std::uint32_t(s), a, b, source.springs.type_of(s)});
  }
  for (std::size_t i = 0; i < network.size(); ++i)
    if (network[i] != no_component) {
      StepShare& share = out[std::size_t(owner_[network[i]])];
      share.nodes.push_back(std::uint32_t(i));
      share.drag_length.push_back(source.drag_length[i]);
    }
  return out;
}

// This rank's networks' nodes (from the networks' owners, in increasing id) and the fixed
// nodes its springs reach, renumbered in increasing id: the step then solves each network as
// the whole system's step would (overdamped.h), its thermal forces keyed by the nodes' ids.
void FixTsgUpdate::hold(StepShare share) {
  nodes_ = std::move(share.nodes);
  std::vector<double> drag_length = std::move(share.drag_length);
  for (const StepSpring& sp : share.springs)
    for (std::uint32_t end : {sp.a, sp.b})
      if (slot(end) != not_fixed) nodes_.push_back(end);
  std::vector<std::uint32_t> order(nodes_.size());
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(),
            [&](std::uint32_t p, std::uint32_t q) { return nodes_[p] < nodes_[q]; });
  std::vector<std::uint32_t> sorted;
  std::vector<double> drag;
  for (std::uint32_t k : order) {
    if (!sorted.empty() && sorted.back() == nodes_[k]) continue;  // a fixed node twice
    sorted.push_back(nodes_[k]);
    drag.push_back(k < drag_length.size() ? drag_length[k] : 0.0);
  }
  nodes_ = std::move(sorted);
  std::vector<std::uint8_t> fixed(nodes_.size(), 0);
  for (std::size_t l = 0; l < nodes_.size(); ++l) fixed[l] = slot(nodes_[l]) != not_fixed;
  held_springs_ = std::move(share.springs);
  std::vector<Spring> springs = held_springs();
  reaction_springs_.clear();
  for (std::size_t k = 0; k < springs.size(); ++k)
    if (fixed[springs[k].a] || fixed[springs[k].b])
      reaction_springs_.push_back({std::uint32_t(k), springs[k]});
  step_ = std::make_unique<OverdampedStep>();
  step_->load(std::move(springs), std::move(fixed), std::move(drag), nodes_);
  x_.assign(nodes_.size(), {});
  f_.assign(nodes_.size(), {});
  dx_.assign(nodes_.size(), {});
}

void FixTsgUpdate::start(const CycleConstants<double>& constants, std::uint64_t first_cycle,
                         const OverdampedConstants* step, const StepSource* source) {
  overdamped_ = step != nullptr;
  if (step) step_constants_ = *step;
  // Each network to the rank that holds most of its atoms now: at the first run, and again at
  // a run once `reassign_every` cycles have passed (filaments diffuse across subdomains; the
  // result does not depend on which rank solves: every rank count makes its steps afresh then).
  if (step && (owner_.empty() || first_cycle >= assigned_at_ + reassign_every)) {
    assign_networks(source);
    assigned_at_ = first_cycle;
  }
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

Vec3d FixTsgUpdate::constant_force(std::uint32_t node) const {
  const auto it = std::lower_bound(outside_.forces.begin(), outside_.forces.end(), node,
                                   [](const NodeForce& f, std::uint32_t n) { return f.node < n; });
  return it != outside_.forces.end() && it->node == node ? it->force : Vec3d{};
}

// The traps on `node`, summed in the order they were given (as the reference sums them).
Vec3d FixTsgUpdate::traps(std::uint32_t node, Vec3d x) const {
  Vec3d sum{};
  auto t = std::lower_bound(
      trap_order_.begin(), trap_order_.end(), node,
      [&](std::uint32_t p, std::uint32_t n) { return outside_.traps[p].node < n; });
  for (; t != trap_order_.end() && outside_.traps[*t].node == node; ++t)
    sum += trap_force(x, outside_.traps[*t].target, outside_.traps[*t].stiffness);
  return sum;
}

// Every rank's fixed atoms' positions go to every rank; each free atom goes as (node, x, f) to
// the rank of its component: its explicit force (its contacts, with the forces from outside
// but no kick: the step draws the thermal forces itself). Each rank adds the springs' forces
// on the fixed nodes it sums to their reactions, solves its components, and returns each atom's
// displacement to the rank it came from, in the order it came. Then each rank moves its atoms:
// a free one by its displacement (its velocity is that), a fixed one by its kinematic
// velocity, its contacts added to its reaction.
std::uint32_t FixTsgUpdate::overdamped_step(std::uint64_t cycle) {
  double** x = atom->x;
  double** v = atom->v;
  double** f = atom->f;
  const LAMMPS_NS::tagint* tag = atom->tag;
  const int* type = atom->type;
  const int nlocal = atom->nlocal;
  const CycleConstants<double>& c = constants_;
  const bool has_external = !outside_.forces.empty();
  int ranks = 1;
  MPI_Comm_size(world, &ranks);
  const int* held_index = atom->ivector[held_slot_];  // set by the assignment before any step
  const auto n_ranks = std::size_t(ranks);
  Exchange& e = exchange_;  // this cycle's buffers (kept from cycle to cycle)
  std::vector<double>& fixed_mine = e.fixed_mine;
  std::vector<std::vector<double>>& out = e.out;
  std::vector<std::vector<int>>& sent = e.sent;
  fixed_mine.clear();
  out.resize(n_ranks);
  sent.resize(n_ranks);
  for (std::size_t r = 0; r < n_ranks; ++r) out[r].clear(), sent[r].clear();
  for (int i = 0; i < nlocal; ++i) {
    const std::uint32_t node = std::uint32_t(tag[i] - 1);
    const Vec3d xi{x[i][0], x[i][1], x[i][2]};
    if (fixed_type_[std::size_t(type[i] - 1)]) {
      fixed_mine.insert(fixed_mine.end(), {double(node), xi.x, xi.y, xi.z});
      continue;
    }
    Vec3d fi{f[i][0], f[i][1], f[i][2]};
    add_outside(
        fi, traps(node, xi), c.gravity, has_external, [&] { return constant_force(node); }, false,
        [] { return Vec3d{}; });
    const auto to = std::size_t(owner_[network_of(i)]);
    out[to].insert(out[to].end(), {double(held_index[i]), xi.x, xi.y, xi.z, fi.x, fi.y, fi.z});
    sent[to].push_back(i);
  }
  // The fixed nodes' positions, on every rank.
  const int fixed_count = int(fixed_mine.size());
  std::vector<int>&counts = e.counts, &offsets = e.offsets;
  counts.assign(n_ranks, 0);
  offsets.assign(n_ranks, 0);
  MPI_Allgather(&fixed_count, 1, MPI_INT, counts.data(), 1, MPI_INT, world);
  for (std::size_t r = 1; r < n_ranks; ++r) offsets[r] = offsets[r - 1] + counts[r - 1];
  std::vector<double>& fixed_all = e.fixed_all;
  fixed_all.resize(std::size_t(offsets.back() + counts.back()));
  MPI_Allgatherv(fixed_mine.data(), fixed_count, MPI_DOUBLE, fixed_all.data(), counts.data(),
                 offsets.data(), MPI_DOUBLE, world);
  for (std::size_t k = 0; k < fixed_all.size(); k += 4)
    if (const std::uint32_t l = held(std::uint32_t(fixed_all[k])); l != not_fixed)
      x_[l] = {fixed_all[k + 1], fixed_all[k + 2], fixed_all[k + 3]};
  // The free atoms to their components' ranks.
  std::vector<double>&send = e.send, &received = e.received;
  all_to_all(out, send, received, e.plan, MPI_DOUBLE, world);
  std::vector<int>&send_counts = e.plan.send_counts, &send_offsets = e.plan.send_offsets,
  &receive_counts = e.plan.receive_counts, &receive_offsets = e.plan.receive_offsets;
  std::vector<std::uint32_t>& local = e.local;
  local.clear();
  for (std::size_t k = 0; k < received.size(); k += 7) {
    const std::uint32_t l = local.emplace_back(std::uint32_t(received[k]));
    x_[l] = {received[k + 1], received[k + 2], received[k + 3]};
    f_[l] = {received[k + 4], received[k + 5], received[k + 6]};
  }
  for (const Reaction& r : reaction_springs_) {  // at the cycle's start, as the reference
    const Spring& sp = r.spring;
    const StepSpring& ids = held_springs_[r.held];
    if (const std::uint32_t a = slot(ids.a); a != not_fixed)
      reactions_[a] += spring_force(x_[sp.a], x_[sp.b], sp.rest, sp.k_a);
    if (const std::uint32_t b = slot(ids.b); b != not_fixed)
      reactions_[b] += spring_force(x_[sp.b], x_[sp.a], sp.rest, sp.k_b);
  }
  std::uint32_t bad = step_->step(step_constants_, cycle, x_, f_, dx_, 1);
  // The displacements back, 3 numbers for each 7 received, in the order received.
  std::vector<double>& back = e.back;
  back.clear();
  for (std::uint32_t l : local) back.insert(back.end(), {dx_[l].x, dx_[l].y, dx_[l].z});
  for (std::size_t r = 0; r < n_ranks; ++r) {
    send_counts[r] = send_counts[r] / 7 * 3, send_offsets[r] = send_offsets[r] / 7 * 3;
    receive_counts[r] = receive_counts[r] / 7 * 3;
    receive_offsets[r] = receive_offsets[r] / 7 * 3;
  }
  std::vector<double>& displacement = e.displacement;
  displacement.resize(send.size() / 7 * 3);
  MPI_Alltoallv(back.data(), receive_counts.data(), receive_offsets.data(), MPI_DOUBLE,
                displacement.data(), send_counts.data(), send_offsets.data(), MPI_DOUBLE, world);
  for (std::size_t r = 0; r < n_ranks; ++r)
    for (std::size_t k = 0; k < sent[r].size(); ++k) {
      const int i = sent[r][k];
      const double* d = displacement.data() + send_offsets[r] + 3 * k;
      v[i][0] = d[0], v[i][1] = d[1], v[i][2] = d[2];
      x[i][0] += d[0], x[i][1] += d[1], x[i][2] += d[2];
    }
  for (int i = 0; i < nlocal; ++i) {
    const std::uint32_t node = std::uint32_t(tag[i] - 1);
    Vec3d xi{x[i][0], x[i][1], x[i][2]}, vi{v[i][0], v[i][1], v[i][2]};
    if (fixed_type_[std::size_t(type[i] - 1)]) {
      step_node(xi, vi, Vec3d{f[i][0], f[i][1], f[i][2]}, &reactions_[slot(node)], c.keep,
                [](Vec3d&) {});
      x[i][0] = xi.x, x[i][1] = xi.y, x[i][2] = xi.z;
    }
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
  const int* type = atom->type;
  const CycleConstants<double>& c = constants_;
  const bool has_external = !outside_.forces.empty();
  std::uint32_t bad = RunStatus::no_node;
  for (int i = 0; i < atom->nlocal; ++i) {
    const std::uint32_t node = std::uint32_t(tag[i] - 1);
    Vec3d xi{x[i][0], x[i][1], x[i][2]}, vi{v[i][0], v[i][1], v[i][2]};
    const bool fixed = fixed_type_[std::size_t(type[i] - 1)];
    step_node(xi, vi, Vec3d{f[i][0], f[i][1], f[i][2]}, fixed ? &reactions_[slot(node)] : nullptr,
              c.keep, [&](Vec3d& fi) {
                add_outside(
                    fi, traps(node, xi), c.gravity, has_external,
                    [&] { return constant_force(node); }, c.kick > 0,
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
