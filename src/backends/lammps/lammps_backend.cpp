// The lammps backend (backends/lammps.h): rank 0 hands every rank's Instance its share of the
// System's atoms (atoms.h), and each runs it; the calls go to the other ranks as
// backends/lammps/collective.h says. Rank 0 keeps each spring's ends and bond type
// (spring_types.h) and, from the first overdamped run, each node's drag length: the overdamped
// step's data, dealt out to the ranks by the networks they solve.
#include <mpi.h>

#include <algorithm>
#include <climits>
#include <cmath>
#include <map>
#include <memory>
#include <stdexcept>
#include <tuple>
#include <utility>

#include "backends/lammps.h"
#include "backends/lammps/atoms.h"
#include "backends/lammps/collective.h"
#include "backends/lammps/fix_tsg_update.h"
#include "backends/lammps/instance.h"
#include "backends/lammps/ranks.h"
#include "backends/overdamped.h"
#include "core/error.h"

namespace tsg {
namespace {

using lammps::Call;

// The atom types: one per class of node (kind, fixed, radius, contact scale), in order of first
// appearance.
struct AtomTypes {
  std::vector<lammps::AtomClass> classes;
  std::vector<int> of_node;  // 1-based
};

AtomTypes atom_types(const Nodes& n) {
  AtomTypes t;
  std::map<std::tuple<bool, bool, double, double>, int> index;
  for (std::size_t i = 0; i < n.size(); ++i) {
    const bool particle = n.kind[i] == NodeKind::particle, fixed = n.fixed[i] != 0;
    const auto [it, added] = index.try_emplace({particle, fixed, n.radius[i], n.contact_scale[i]},
                                               int(t.classes.size()) + 1);
    if (added) t.classes.push_back({n.radius[i], n.contact_scale[i], particle, fixed});
    t.of_node.push_back(it->second);
  }
  return t;
}

// How far beyond its subdomain a rank holds ghost atoms: every bond partner of an atom it owns
// must be among them, so the longest spring (now or at rest) with half of it again for its
// stretching, plus the skin the atoms may move between rebuilds.
double ghost_cutoff(double longest, double skin) { return 1.5 * std::max(longest, 1.0) + skin; }

double ghost_cutoff(const System& s, double skin) {
  double longest = 0;
  for (const Spring& sp : s.springs)
    longest = std::max({longest, sp.rest, norm(s.nodes.position[sp.b] - s.nodes.position[sp.a])});
  return ghost_cutoff(longest, skin);
}

// The box around the nodes.
struct Bounds {
  Vec3d lo{-1, -1, -1}, hi{1, 1, 1};
};

Bounds bounds(const Nodes& n) {
  Bounds b;
  if (n.size() > 0) b.lo = b.hi = n.position[0];
  for (const Vec3d& x : n.position) {
    b.lo = {std::min(b.lo.x, x.x), std::min(b.lo.y, x.y), std::min(b.lo.z, x.z)};
    b.hi = {std::max(b.hi.x, x.x), std::max(b.hi.y, x.y), std::max(b.hi.z, x.z)};
  }
  return b;
}

// The edge of the cube of the domain (the box with its margin) that a node has: how sparse the
// nodes are.
double edge_per_node(const Nodes& n, const Bounds& box, double margin) {
  const Vec3d edge = box.hi - box.lo + Vec3d{2 * margin, 2 * margin, 2 * margin};
  return std::cbrt(edge.x * edge.y * edge.z / double(std::max<std::size_t>(n.size(), 1)));
}

// LAMMPS's bins, of which it keeps an int each over a rank's whole subdomain. Those it sorts
// its atoms by (for the memory order of its loops): half the lists' bins (its default) where
// the nodes are dense, else about one node a bin (at the default, the 10^6-node swarm, a node
// per 189 cubic diameters, took 1.5 GB of them, about 690 bins a node). Those of the neighbour
// lists: the list cut-off where the nodes are dense (the cpu backend's cells), else about eight
// bins a node: LAMMPS also clears every bin at each list build, and in the overdamped swarm of
// examples/ (a node per 3,900 cubic diameters, lists rebuilt nearly every step) the list
// cut-off's bins (1.8 diameters: 2.7 kB a node) made it 1.6 times as slow on 2 ranks as bins of
// 8.2 (docs/mpi.md); the thesis's denser swarms ran as fast with either.
struct Bins {
  double sort = 0, neighbour = 0;
};

Bins bins(const Nodes& n, const Bounds& box, double margin, double list_bin) {
  const double edge = edge_per_node(n, box, margin);
  return {std::max(0.5 * list_bin, edge), std::max(list_bin, 0.5 * edge)};
}

double checked_skin(double skin) {
  if (skin == 0) return lammps_skin;
  require_positive("lammps backend: neighbour-list skin (0: lammps_skin)", skin);
  return skin;
}

EndsOf ends(const System& s) {
  return [&s](std::size_t k) { return std::pair{s.springs[k].a, s.springs[k].b}; };
}

// Each node's spring network, which its atom carries as its molecule id (atoms.h).
std::vector<std::uint32_t> networks(const System& s) {
  return spring_networks(s.nodes.fixed, s.springs.size(), ends(s));
}

class LammpsBackend final : public Backend {
 public:
  LammpsBackend(double skin, MPI_Comm comm, bool drive)
      : skin_(checked_skin(skin)), comm_(comm), drive_(drive), instance_(comm, skin_) {
    static std::int32_t instances = 0;
    id_ = instances++;
    MPI_Comm_rank(comm_, &rank_);
    MPI_Comm_size(comm_, &ranks_);
    lammps::Header h;
    h.skin = skin_;
    tell(Call::make, h);
  }
  ~LammpsBackend() override { tell(Call::destroy); }

  std::string name() const override { return "lammps"; }
  double epsilon() const override { return std::numeric_limits<double>::epsilon(); }
  // Rank 0's share (LAMMPS's timer), for `tsg bench`.
  std::vector<StepTime> step_times() const override { return instance_.step_times(); }
  std::string device() const override {
    return "host, LAMMPS on " + std::to_string(ranks_) + " MPI rank" + (ranks_ > 1 ? "s" : "");
  }

  void load(const System& system) override {
    if (system.nodes.size() >= std::size_t(INT_MAX) || system.springs.size() >= INT_MAX)
      throw ParameterError("lammps backend: at most 2^31 - 2 nodes and springs (LAMMPS's ids)");
    const AtomTypes types = atom_types(system.nodes);
    spring_types_ = std::make_unique<lammps::SpringTypes>(system.springs);
    lammps::LoadData d;
    d.classes = types.classes;
    d.spring_classes = spring_types_->classes();
    for (std::size_t i = 0; i < system.nodes.size(); ++i)
      if (system.nodes.fixed[i]) d.fixed_nodes.push_back(std::uint32_t(i));
    d.nodes = system.nodes.size();
    d.ghost_cutoff = ghost_cutoff(system, skin_);
    double largest = 0;
    for (const lammps::AtomClass& c : types.classes) largest = std::max(largest, c.radius);
    const double list_bin = std::max(2 * largest + skin_, 1.0);  // the largest list cut-off
    const Bounds box = bounds(system.nodes);
    const Bins b = bins(system.nodes, box, d.ghost_cutoff, list_bin);
    d.sort_bin = b.sort;
    d.neighbour_bin = b.neighbour;
    const Vec3d margin{d.ghost_cutoff, d.ghost_cutoff, d.ghost_cutoff};
    d.lo = box.lo - margin;
    d.hi = box.hi + margin;
    d.springs = system.springs.size();
    tell(Call::load);
    lammps::share(d, comm_);
    const std::vector<std::uint32_t> network = networks(system);
    const lammps::AtomSource source{system.nodes, types.of_node, network, *spring_types_};
    instance_.load(d, &source);
    units_ = system.units;
    ghost_cutoff_ = d.ghost_cutoff;
    reactions_.assign(d.fixed_nodes.size(), {});
    drag_length_.clear();
    network_.clear();
    step_loaded_ = false;
  }

  void set_external(const ExternalForces& external) override {
    lammps::OutsideForces e = lammps::outside_forces(external);
    tell(Call::set_external);
    lammps::share(e, comm_);
    instance_.set_external(e);
  }

  NodeState state() const override {
    tell(Call::state);
    // Rank 0 alone needs the state where it drives the other ranks (they only serve).
    return instance_.state(!drive_);
  }

  void move_fixed(const std::vector<KinematicMove>& moves) override {
    std::vector<KinematicMove> m = moves;
    tell(Call::move_fixed);
    lammps::share(m, comm_);
    instance_.move_fixed(m);
  }

  std::vector<Vec3d> fixed_reactions() const override { return reactions_; }

  void update_springs(const std::vector<Spring>& springs) override {
    lammps::SpringTypesUpdate u = spring_types_->update(springs);
    double longest = 0;  // springs made longer than the ghost cut-off was made for: a longer one
    for (const Spring& sp : springs) longest = std::max(longest, sp.rest);
    if (const double needed = ghost_cutoff(longest, skin_); needed > ghost_cutoff_)
      u.ghost_cutoff = ghost_cutoff_ = needed;
    tell(Call::update_springs);
    lammps::share(u, comm_);
    instance_.update_springs(u);
  }

  // The networks again, on rank 0 (refused there, before the other ranks are told, for a
  // network without drag), and their count to every rank; rank 0 keeps each node's network and
  // drag for the shares it deals out.
  void load_step(const System& system) override {
    network_ = spring_networks(system.nodes.fixed, system.nodes.drag_length, system.springs.size(),
                               ends(system));
    lammps::StepData step;
    for (const std::uint32_t p : network_)
      if (p != no_component) step.networks = std::max<std::uint64_t>(step.networks, p + 1);
    tell(Call::load_step);
    lammps::share(step, comm_);
    instance_.load_step(step);
    drag_length_ = system.nodes.drag_length;
    step_loaded_ = true;
  }

  RunStatus run(const Environment& env, std::uint64_t first_cycle, std::uint64_t cycles) override {
    if (cycles == 0) return {};
    lammps::RunRequest r;
    r.constants = cycle_constants<double>(env);
    r.overdamped = env.overdamped();
    if (r.overdamped) r.step = overdamped_constants(env, units_);
    if (r.overdamped && !step_loaded_)
      throw std::logic_error("lammps backend: an overdamped run before load_step");
    r.collision_strength = env.collision_strength;
    r.contact_force_cap = env.contact_force_cap;
    r.exclude_bonded_contacts = env.exclude_bonded_contacts;
    r.first_cycle = first_cycle;
    r.cycles = cycles;
    tell(Call::run);
    lammps::share(r, comm_);
    const lammps::StepSource source{*spring_types_, network_, drag_length_};
    lammps::RunResult result = instance_.run(r, &source);
    reactions_ = std::move(result.reactions);
    return result.status;
  }

 private:
  // Names the call to the other ranks when they serve this one (after lammps_join_ranks).
  void tell(Call call, lammps::Header h = {}) const {
    if (!drive_) return;
    h.call = call;
    h.instance = id_;
    lammps::share(h, comm_);
  }

  double skin_;
  MPI_Comm comm_;
  bool drive_;
  std::int32_t id_ = 0;
  int rank_ = 0, ranks_ = 1;
  lammps::Instance instance_;
  std::vector<Vec3d> reactions_;
  Units units_;  // of the loaded system: the overdamped dynamics' constants
  double ghost_cutoff_ = 0;
  std::unique_ptr<lammps::SpringTypes> spring_types_;
  // Per node, from load_step: the overdamped step's.
  std::vector<std::uint32_t> network_;
  std::vector<double> drag_length_;
  bool step_loaded_ = false;
};

}  // namespace

std::unique_ptr<Backend> make_lammps_backend(double skin) {
  lammps::start_mpi();
  return std::make_unique<LammpsBackend>(skin, MPI_COMM_WORLD, lammps::drives_other_ranks());
}

std::unique_ptr<Backend> make_lammps_backend_on_this_rank(double skin) {
  lammps::start_mpi();
  return std::make_unique<LammpsBackend>(skin, MPI_COMM_SELF, false);
}

}  // namespace tsg
