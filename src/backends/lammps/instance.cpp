#include "backends/lammps/instance.h"

#include <algorithm>
#include <climits>
#include <cstdio>
#include <set>
#include <utility>

#include "atom.h"
#include "backends/lammps/atoms.h"
#include "backends/lammps/bond_tsg_spring.h"
#include "backends/lammps/fix_tsg_update.h"
#include "backends/lammps/screen.h"
#include "force.h"
#include "lammps.h"
#include "library.h"
#include "modify.h"
#include "neighbor.h"
#include "timer.h"
#include "update.h"

namespace tsg::lammps {
namespace {

using LAMMPS_NS::LAMMPS;

template <class T>
LAMMPS_NS::Fix* make_fix(LAMMPS* lmp, int narg, char** arg) {
  return new T(lmp, narg, arg);
}
LAMMPS_NS::Pair* make_contact_pair(LAMMPS* lmp) { return new PairTsgContact(lmp); }
LAMMPS_NS::Bond* make_spring_bond(LAMMPS* lmp) { return new BondTsgSpring(lmp); }

void register_styles(LAMMPS* lmp) {
  (*lmp->modify->fix_map)["tsg/update"] = &make_fix<FixTsgUpdate>;
  (*lmp->force->pair_map)["tsg/contact"] = &make_contact_pair;
  (*lmp->force->bond_map)["tsg/spring"] = &make_spring_bond;
}

}  // namespace

std::string number17(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

Instance::Instance(MPI_Comm comm, double skin) : comm_(comm), skin_(skin) {}

Instance::~Instance() { delete lmp_; }

void Instance::command(const std::string& c) { lammps_command(lmp_, c.c_str()); }

void Instance::load(const LoadData& d, const AtomSource* source) {
  delete lmp_;
  lmp_ = nullptr;
  bond_ = nullptr;
  nodes_ = d.nodes;
  int rank = 0;
  MPI_Comm_rank(comm_, &rank);
  const char* args[] = {"tsg", "-screen", "none", "-log", "none", "-nocite", nullptr};
  lmp_ = new LAMMPS(6, const_cast<char**>(args), comm_);
  if (rank == 0) lmp_->screen = errors_and_warnings_to_stderr();
  register_styles(lmp_);
  exclude_bonded_ = true;
  ran_ = false;
  command("units lj");
  command("atom_style bond");
  // Atoms sorted by space every 1000 steps (lammps_backend.cpp: sort_bin).
  command("atom_modify map yes sort 1000 " + number17(d.sort_bin));
  command("boundary m m m");
  command("newton off");  // every style adds forces to the atoms its rank owns
  command("comm_modify cutoff " + number17(d.ghost_cutoff));
  command("neighbor " + number17(skin_) + " bin");
  // Bins of at least the whole list cut-off (LAMMPS's default is half; lammps_backend.cpp:
  // bins). Measured on chains_1e6 (docs/performance.md): half-size bins, 8 times as many and
  // nearly all empty at these densities, took 85-92 ms per step for the builds against 64.
  command("neigh_modify delay 0 every 1 check yes binsize " + number17(d.neighbour_bin));
  const bool springs = !d.spring_classes.empty();
  if (springs) command("bond_style tsg/spring");
  create_atoms(lmp_, comm_, d, source);
  // Contacts between bonded pairs off (their 1-2 weight 0; the 1-3 and 1-4 at 1 keep every
  // other pair's): LAMMPS builds its list of each atom's bonded partners here, where the 1-3
  // and 1-4 weights change from their defaults of 0.
  command("special_bonds lj/coul 0.0 1.0 1.0");
  command("pair_style tsg/contact");
  pair_ = static_cast<PairTsgContact*>(lmp_->force->pair);
  pair_->set_classes(d.classes);
  command("pair_coeff * *");
  if (springs) {
    bond_ = static_cast<BondTsgSpring*>(lmp_->force->bond);
    bond_->set_classes(d.spring_classes);
    command("bond_coeff *");
  }
  // Per atom, its index in its network's solving rank's step (fix tsg/update: mark_held).
  command(std::string("fix tsg_held all property/atom i_") + FixTsgUpdate::held_property +
          " ghost no");
  command("fix tsg_update all tsg/update");
  update_fix_ = static_cast<FixTsgUpdate*>(lmp_->modify->fix[lmp_->modify->find_fix("tsg_update")]);
  update_fix_->set_fixed(d.classes, d.fixed_nodes);
  update_fix_->set_spring_classes(d.spring_classes);
  command("thermo_style custom step");
  command("thermo 0");
  times_ = {{"contacts (pair tsg/contact)"},
            {"springs (bond tsg/spring)"},
            {"neighbour lists"},
            {"communication"},
            {"update (fix tsg/update)"}};
}

void Instance::load_step(const StepData& d) { update_fix_->load_step(d); }

void Instance::set_external(const OutsideForces& outside) { update_fix_->set_external(outside); }

void Instance::move_fixed(const std::vector<KinematicMove>& moves) {
  if (moves.empty()) return;
  std::vector<int> ids;
  std::vector<double> x, v;
  for (const KinematicMove& m : moves) {
    ids.push_back(int(m.node) + 1);
    x.insert(x.end(), {m.position.x, m.position.y, m.position.z});
    v.insert(v.end(), {m.velocity.x, m.velocity.y, m.velocity.z});
  }
  lammps_scatter_atoms_subset(lmp_, const_cast<char*>("x"), 1, 3, int(ids.size()), ids.data(),
                              x.data());
  lammps_scatter_atoms_subset(lmp_, const_cast<char*>("v"), 1, 3, int(ids.size()), ids.data(),
                              v.data());
}

void Instance::update_springs(const SpringTypesUpdate& u) {
  if (u.ghost_cutoff > 0) {  // taken at the next run's setup
    command("comm_modify cutoff " + number17(u.ghost_cutoff));
    cutoff_changed_ = true;
  }
  if (bond_) bond_->set_classes(u.classes);
  update_fix_->set_spring_classes(u.classes);
  update_fix_->retype(u.retypes);
  retype(u.retypes);
}

// Each bond that changes type, on each of its ends that this rank owns (`newton off`: both
// ends hold it); the k-th retype of a pair of atoms and a type takes the k-th such bond, as
// both ends keep their bonds in the data file's order. Then the bond list again.
void Instance::retype(const std::vector<Retype>& retypes) {
  if (retypes.empty()) return;
  LAMMPS_NS::Atom* atom = lmp_->atom;
  std::set<std::pair<int, int>> done;  // (local atom, bond slot) retyped by this call
  const auto at = [&](std::uint32_t node, std::uint32_t partner, const Retype& r) {
    const int i = atom->map(LAMMPS_NS::tagint(node) + 1);
    if (i < 0 || i >= atom->nlocal) return;
    for (int m = 0; m < atom->num_bond[i]; ++m)
      if (atom->bond_atom[i][m] == LAMMPS_NS::tagint(partner) + 1 &&
          atom->bond_type[i][m] == r.from && done.insert({i, m}).second) {
        atom->bond_type[i][m] = r.to;
        return;
      }
  };
  for (const Retype& r : retypes) {
    at(r.low, r.high, r);
    at(r.high, r.low, r);
  }
  if (ran_) lmp_->neighbor->build_topology();  // before the first run its setup builds it
}

RunResult Instance::run(const RunRequest& r, const StepSource* source) {
  RunResult result;
  RunStatus& status = result.status;
  // LAMMPS's setup (re-initialised styles, atoms exchanged, ghosts and lists built anew, forces
  // computed once) is needed by the first run, after a change of the special bonds and after
  // one of the ghost cut-off (springs made longer); later runs go on as one run would (`pre
  // no`: a moved kinematic node is a displacement its neighbour-list check sees; our styles'
  // tables need no re-initialisation).
  bool setup = !ran_ || cutoff_changed_;
  cutoff_changed_ = false;
  if (r.exclude_bonded_contacts != exclude_bonded_) {
    exclude_bonded_ = r.exclude_bonded_contacts;
    command(std::string("special_bonds lj/coul ") + (exclude_bonded_ ? "0.0" : "1.0") + " 1.0 1.0");
    setup = true;
  }
  ran_ = true;
  pair_->set_environment(r.collision_strength, r.contact_force_cap);
  // The overdamped step sums the springs itself: their styles are off then.
  if (bond_) bond_->set_enabled(!r.overdamped);
  update_fix_->start(r.constants, r.first_cycle, r.overdamped ? &r.step : nullptr, source);
  const LAMMPS_NS::bigint first_step = lmp_->update->ntimestep;
  for (std::uint64_t left = r.cycles; left > 0 && status.bad_node == RunStatus::no_node;) {
    const std::uint64_t n = std::min<std::uint64_t>(left, INT_MAX / 2);  // LAMMPS's int steps
    // The list builds of the steps (a setup's own build resets the count).
    const LAMMPS_NS::bigint builds = setup ? 0 : lmp_->neighbor->ncalls;
    command("run " + std::to_string(n) + (setup ? " pre yes" : " pre no") + " post no");
    setup = false;
    status.neighbour_list_builds += std::uint64_t(lmp_->neighbor->ncalls - builds);
    lmp_->timer->reset_timeout();
    const LAMMPS_NS::Timer::ttype category[] = {LAMMPS_NS::Timer::PAIR, LAMMPS_NS::Timer::BOND,
                                                LAMMPS_NS::Timer::NEIGH, LAMMPS_NS::Timer::COMM,
                                                LAMMPS_NS::Timer::MODIFY};
    for (std::size_t k = 0; k < times_.size(); ++k) {
      times_[k].launches += std::uint64_t(lmp_->update->nsteps);
      times_[k].seconds += lmp_->timer->get_wall(category[k]);
    }
    times_[3].bytes_per_launch = 24.0 * lmp_->atom->nghost;
    status.bad_node = update_fix_->bad_node();
    left -= n;
  }
  status.cycles_done = std::uint64_t(lmp_->update->ntimestep - first_step);
  std::uint64_t counts[2] = {0, 0}, sums[2] = {0, 0};
  pair_->take_counts(counts[0], counts[1]);
  MPI_Allreduce(counts, sums, 2, MPI_UINT64_T, MPI_SUM, comm_);
  status.contacts = sums[0];
  status.capped_contacts = sums[1];
  result.reactions = update_fix_->reactions();
  return result;
}

// Each rank's atoms as (node, position, velocity) to rank 0, one rank at a time in pieces of
// 2^20 atoms (7 doubles each: 59 MB), placed there by node: rank 0 holds the state and one
// piece beside it, not every rank's atoms again (and the sender one piece of its own).
NodeState Instance::state(bool everywhere) const {
  int rank = 0, ranks = 1;
  MPI_Comm_rank(comm_, &rank);
  MPI_Comm_size(comm_, &ranks);
  const LAMMPS_NS::Atom* atom = lmp_->atom;
  constexpr std::size_t per_atom = 7, piece = std::size_t(1) << 20;
  const std::size_t size = rank == 0 || everywhere ? nodes_ : 0;
  NodeState out{std::vector<Vec3d>(size), std::vector<Vec3d>(size)};
  std::vector<double> atoms;
  const auto place = [&](const std::vector<double>& values) {
    for (std::size_t k = 0; k < values.size(); k += per_atom) {
      const auto node = std::size_t(values[k]);
      out.position[node] = {values[k + 1], values[k + 2], values[k + 3]};
      out.velocity[node] = {values[k + 4], values[k + 5], values[k + 6]};
    }
  };
  const int count = atom->nlocal;
  std::vector<int> counts(rank == 0 ? std::size_t(ranks) : 0);
  MPI_Gather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, comm_);
  for (int r = 0; r < ranks; ++r) {
    if (rank != 0 && rank != r) continue;
    const std::size_t n = rank == 0 ? std::size_t(counts[std::size_t(r)]) : std::size_t(count);
    for (std::size_t first = 0; first < n; first += piece) {
      const std::size_t last = std::min(first + piece, n);
      if (rank == r) {
        atoms.clear();
        atoms.reserve(per_atom * (last - first));
        for (std::size_t i = first; i < last; ++i)
          atoms.insert(atoms.end(), {double(atom->tag[i] - 1), atom->x[i][0], atom->x[i][1],
                                     atom->x[i][2], atom->v[i][0], atom->v[i][1], atom->v[i][2]});
        if (r != 0) MPI_Send(atoms.data(), int(atoms.size()), MPI_DOUBLE, 0, 1, comm_);
      } else {
        atoms.resize(per_atom * (last - first));
        MPI_Recv(atoms.data(), int(atoms.size()), MPI_DOUBLE, r, 1, comm_, MPI_STATUS_IGNORE);
      }
      if (rank == 0) place(atoms);
    }
  }
  static_assert(sizeof(Vec3d) == 3 * sizeof(double));
  if (everywhere && ranks > 1) {
    MPI_Datatype node_values;
    MPI_Type_contiguous(3, MPI_DOUBLE, &node_values);
    MPI_Type_commit(&node_values);
    for (std::vector<Vec3d>* v : {&out.position, &out.velocity})
      MPI_Bcast(v->data(), int(v->size()), node_values, 0, comm_);
    MPI_Type_free(&node_values);
  }
  return out;
}

}  // namespace tsg::lammps
