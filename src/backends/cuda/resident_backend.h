// A Backend whose whole state lives in the memory of a `Device` and whose cycles are
// record_cycle (cycle.h) run by that device: the CUDA device (cuda.cu, the cuda backend); the
// host with OpenMP's threads (backends/host_device.h, the cpu backend); the host with a serial
// loop (the tests of the bodies). Uploads happen in load and in the setters, downloads in
// state() and once per run (its counters); never inside the cycle loop.
//
// A Device provides Buffer<T> (data, size), upload / zero / download (which size the buffer),
// prepare(nodes, springs) (at load and when the springs change), run_cycles(data, parity,
// cycles), refill(data), apply(n, body) (one launch, outside any recording), scan_scratch(n),
// name() and step_times(). A device that records launch sequences compares the CycleData it
// gets with the one it recorded for.
#pragma once

#include <algorithm>
#include <cstring>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "backends/cuda/cycle.h"
#include "backends/overdamped.h"
#include "core/adjacency.h"
#include "core/backend.h"
#include "core/error.h"

namespace tsg::cuda {

// Vec3's conversion, called by name (nvcc 13 reads Vec3<S>(v) as aggregate initialisation).
template <class S, class R>
Vec3<S> convert(Vec3<R> v) {
  return v.operator Vec3<S>();
}

// Neighbour entries stored per row at first; the capacity grows to the longest row seen.
inline constexpr std::uint32_t initial_row_capacity = 32;

template <class R, class Device>
class ResidentBackend final : public Backend {
 public:
  ResidentBackend(Device device, std::string name, double skin,
                  std::uint32_t row_capacity = initial_row_capacity)
      : dev_(std::move(device)),
        name_(std::move(name)),
        skin_(R(skin)),
        row_capacity_(row_capacity) {
    if (skin != 0) require_positive(name_ + " backend: neighbour-list skin (0: tuned)", skin);
  }

  std::string name() const override { return name_; }
  double epsilon() const override { return std::numeric_limits<R>::epsilon(); }
  std::string device() const override { return dev_.name(); }
  std::vector<StepTime> step_times() const override { return dev_.step_times(); }

  void load(const System& system) override {
    const Nodes& n = system.nodes;
    const std::size_t count = n.size();
    std::vector<Vec3<R>> x(count), v(count);
    std::vector<R> radius(count);
    std::vector<std::uint8_t> is_particle(count, 0);
    std::vector<std::uint32_t> particles, fixed_slot(count, 0);
    std::vector<R> scale(count);
    bool scaled = false;
    fixed_count_ = 0;
    max_radius_ = 0;
    for (std::uint32_t i = 0; i < count; ++i) {
      x[i] = convert<R>(n.position[i]);
      v[i] = convert<R>(n.velocity[i]);
      radius[i] = R(n.radius[i]);
      scale[i] = R(n.contact_scale[i]);
      scaled = scaled || n.contact_scale[i] != 1.0;
      if (n.fixed[i]) fixed_slot[i] = fixed_count_++;
      if (n.kind[i] == NodeKind::particle) {
        particles.push_back(i);
        is_particle[i] = 1;
        max_radius_ = std::max(max_radius_, radius[i]);
      }
    }
    nodes_ = std::uint32_t(count);
    members_ = std::uint32_t(particles.size());
    cell_capacity_ = std::uint32_t(std::max<std::uint64_t>(8 * std::uint64_t(members_), 27));
    dev_.upload(x_[0], x);
    dev_.zero(x_[1], count);
    dev_.upload(v_, v);
    dev_.upload(radius_, radius);
    dev_.upload(fixed_, n.fixed);
    dev_.upload(is_particle_, is_particle);
    dev_.upload(particles_, particles);
    dev_.upload(scale_, scaled ? scale : std::vector<R>{});
    dev_.upload(fixed_slot_, fixed_slot);
    dev_.zero(reaction_, fixed_count_);
    dev_.zero(contact_, count);
    dev_.zero(trap_, count);
    dev_.zero(x_build_, count);
    const SpringAdjacency<R> springs = SpringAdjacency<R>::build(system.springs, count);
    dev_.upload(spring_offset_, springs.offset);
    dev_.upload(spring_other_, springs.other);
    dev_.upload(spring_rest_, springs.rest);
    dev_.upload(spring_k_, springs.k);
    const ParticleBonds bonds = ParticleBonds::build(system.springs, is_particle);
    dev_.upload(bond_offset_, bonds.offset);
    dev_.upload(bond_other_, bonds.other);
    spring_entries_ = std::uint32_t(springs.other.size());
    dev_.prepare(count, springs);
    dev_.zero(cell_start_, std::size_t(cell_capacity_) + 1);
    dev_.zero(cell_fill_, cell_capacity_);
    dev_.zero(scan_partial_, dev_.scan_scratch(std::size_t(cell_capacity_) + 1));
    dev_.zero(member_cell_, members_);
    dev_.zero(sorted_member_, members_);
    dev_.zero(sorted_node_, members_);
    dev_.zero(sorted_, members_);
    dev_.zero(row_count_, members_);
    allocate_rows();
    BuildState<R> build;
    build.tunes = skin_ == 0 ? 1 : 0;
    build.skin = skin_ == 0 ? R(build.tuner.skin) : skin_;
    build.move2 = rebuild_move2(build.skin);
    dev_.upload(build_, std::vector<BuildState<R>>{build});
    dev_.zero(run_, 1);
    dev_.zero(params_, 1);
    external_host_.clear();
    external_.resize(0);
    trap_groups_ = 0;
    trap_layout_.clear();
    parity_ = 0;
    built_ = false;
    overdamped_.reset();
    units_ = system.units;
    solved_.clear();
  }

  void set_external(const ExternalForces& e) override {
    std::vector<Vec3<R>> external;
    if (!e.force.empty()) {
      external.resize(e.force.size());
      for (std::size_t i = 0; i < e.force.size(); ++i) external[i] = convert<R>(e.force[i]);
    }
    if (external != external_host_) {  // a trap moved: the forces stay where they are
      dev_.upload(external_, external);
      external_host_ = std::move(external);
    }
    // Traps grouped by node (each group summed by one thread), in their order within a group.
    std::vector<std::uint32_t> order(e.traps.size());
    for (std::uint32_t t = 0; t < order.size(); ++t) order[t] = t;
    std::stable_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
      return e.traps[a].node < e.traps[b].node;
    });
    std::vector<std::uint32_t> start, node;
    std::vector<Vec3<R>> target;
    std::vector<R> k;
    for (std::uint32_t t : order) {
      if (node.empty() || node.back() != e.traps[t].node) {
        start.push_back(std::uint32_t(target.size()));
        node.push_back(e.traps[t].node);
      }
      target.push_back(convert<R>(e.traps[t].target));
      k.push_back(R(e.traps[t].stiffness));
    }
    start.push_back(std::uint32_t(target.size()));
    std::vector<std::uint32_t> layout = start;
    layout.insert(layout.end(), node.begin(), node.end());
    if (layout != trap_layout_) {  // other nodes or counts: a new layout
      dev_.upload(trap_start_, start);
      dev_.upload(trap_node_, node);
      trap_layout_ = std::move(layout);
      trap_groups_ = std::uint32_t(node.size());
    }
    dev_.upload(trap_target_, target);  // same sizes as before: in place
    dev_.upload(trap_k_, k);
  }

  NodeState state() const override {
    std::vector<Vec3<R>> x, v;
    dev_.download(x, x_[parity_], nodes_);
    dev_.download(v, v_, nodes_);
    NodeState s;
    s.position.resize(nodes_);
    s.velocity.resize(nodes_);
    for (std::size_t i = 0; i < nodes_; ++i) {
      s.position[i] = convert<double>(x[i]);
      s.velocity[i] = convert<double>(v[i]);
    }
    return s;
  }

  std::optional<HostState> host_state() override {
    if constexpr (std::is_same_v<Buffer<Vec3<R>>, std::vector<Vec3<R>>>) {
      static_assert(sizeof(Vec3<R>) == 3 * sizeof(R));
      solved_.clear();  // the overdamped dynamics' positions in double: written over here
      return HostState{x_[parity_].data(), v_.data(), nodes_, int(sizeof(R))};
    } else {
      return std::nullopt;
    }
  }

  void move_fixed(const std::vector<KinematicMove>& moves) override {
    std::vector<Move<R>> last;  // one per node, the last given, as if applied in order
    for (auto m = moves.rbegin(); m != moves.rend(); ++m)
      if (std::none_of(last.begin(), last.end(),
                       [&](const Move<R>& l) { return l.node == m->node; }))
        last.push_back({m->node, convert<R>(m->position), convert<R>(m->velocity)});
    if (last.empty()) return;
    dev_.upload(moves_, last);
    dev_.apply(last.size(), ApplyMoves<R>{data(), parity_, moves_.data()});
  }

  std::vector<Vec3d> fixed_reactions() const override {
    std::vector<Vec3<R>> r;
    dev_.download(r, reaction_, fixed_count_);
    std::vector<Vec3d> out(r.size());
    for (std::size_t i = 0; i < r.size(); ++i) out[i] = convert<double>(r[i]);
    return out;
  }

  // Same sizes, so the buffers stay where they are (and recorded launches stay valid).
  void update_springs(const std::vector<Spring>& springs) override {
    const SpringAdjacency<R> a = SpringAdjacency<R>::build(springs, nodes_);
    dev_.upload(spring_rest_, a.rest);
    dev_.upload(spring_k_, a.k);
    dev_.prepare(nodes_, a);
    if (overdamped_) overdamped_->update_springs(springs);
  }

  void load_step(const System& system) override {
    if constexpr (host_step) {
      overdamped_.emplace();
      overdamped_->load(system);
    }
  }

  RunStatus run(const Environment& env, std::uint64_t first_cycle, std::uint64_t cycles) override {
    RunCounters counters;
    counters.cycle = first_cycle;
    counters.force_rebuild = (built_ && env.exclude_bonded_contacts != list_excludes_) ? 1 : 0;
    if (cycles > 0) {
      list_excludes_ = env.exclude_bonded_contacts;
      built_ = true;  // the first cycle builds if nothing was built
    }
    dev_.upload(params_, std::vector<CycleConstants<R>>{cycle_constants<R>(env)});
    dev_.upload(run_, std::vector<RunCounters>{counters});
    dev_.zero(reaction_, fixed_count_);
    if (env.overdamped())
      run_overdamped(env, cycles);
    else
      dev_.run_cycles(data(), parity_, cycles);
    if (!env.overdamped() && cycles > 0) solved_.clear();  // the positions moved on here
    std::vector<RunCounters> done;
    dev_.download(done, run_, 1);
    const RunCounters& c = done[0];
    parity_ ^= int(c.cycles_done & 1);
    if (c.max_row > row_capacity_) {  // store the long rows in full from now on
      row_capacity_ = c.max_row + c.max_row / 4;
      allocate_rows();
      dev_.refill(data());
    }
    RunStatus s;
    s.cycles_done = c.cycles_done;
    s.contacts = c.contacts;
    s.capped_contacts = c.capped;
    s.neighbour_list_builds = c.builds;
    s.bad_node = c.bad_node;
    return s;
  }

 private:
  // Cycles of the overdamped dynamics: the explicit forces on the device, the step on the host
  // (its positions in double, kept between runs while nothing else moves the free nodes), the
  // positions back. Host devices only: the step's sparse solves have no device version yet.
  void run_overdamped(const Environment& env, std::uint64_t cycles) {
    if constexpr (host_step) {
      if (!overdamped_)
        throw std::logic_error(name_ + " backend: an overdamped run before load_step");
      if (explicit_.size() != nodes_) dev_.zero(explicit_, nodes_);
      if (solved_.empty()) {
        solved_.resize(nodes_);
        for (std::uint32_t i = 0; i < nodes_; ++i) solved_[i] = convert<double>(x_[parity_][i]);
      }
      force_.resize(nodes_);
      step_.resize(nodes_);
      const OverdampedConstants k = overdamped_constants(env, units_);
      CycleData<R> d = data();
      RunCounters& run = run_[0];
      int parity = parity_;
      for (std::uint64_t c = 0; c < cycles && !run.stopped; ++c, parity ^= 1) {
        dev_.explicit_forces(d, parity);
        for (std::uint32_t i = 0; i < nodes_; ++i) {
          force_[i] = convert<double>(explicit_[i]);
          if (fixed_[i]) solved_[i] = convert<double>(x_[parity][i]);
        }
        const std::uint32_t bad = overdamped_->step(k, run.cycle, solved_, force_, step_,
                                                    dev_.host_threads());
        dev_.apply(nodes_, Displace<R>{{d}, parity, solved_.data(), step_.data()});
        run.bad_node = std::min(run.bad_node, bad);
        dev_.apply(1, EndCycle<R>{{d}});
      }
    } else {
      (void)env;
      (void)cycles;
      throw ParameterError(name_ +
                           " backend: the overdamped dynamics runs on the cpu and reference "
                           "backends (its sparse solves are on the host); use --backend cpu");
    }
  }

  template <class T>
  using Buffer = typename Device::template Buffer<T>;

  void allocate_rows() {
    dev_.zero(row_node_, std::size_t(row_capacity_) * members_);
    dev_.zero(row_touch_, std::size_t(row_capacity_) * members_);
  }

  CycleData<R> data() {
    CycleData<R> d;
    d.nodes = nodes_;
    d.members = members_;
    d.cell_capacity = cell_capacity_;
    d.row_capacity = row_capacity_;
    d.trap_groups = trap_groups_;
    d.spring_entries = spring_entries_;
    d.max_radius = max_radius_;
    d.x[0] = x_[0].data();
    d.x[1] = x_[1].data();
    d.v = v_.data();
    d.radius = radius_.data();
    d.fixed = fixed_.data();
    d.is_particle = is_particle_.data();
    d.particles = particles_.data();
    d.scale = scale_.size() ? scale_.data() : nullptr;
    d.fixed_slot = fixed_slot_.data();
    d.reaction = reaction_.data();
    d.contact = contact_.data();
    d.trap = trap_.data();
    d.explicit_force = explicit_.size() ? explicit_.data() : nullptr;
    d.external = external_host_.empty() ? nullptr : external_.data();
    d.spring_offset = spring_offset_.data();
    d.spring_other = spring_other_.data();
    d.spring_rest = spring_rest_.data();
    d.spring_k = spring_k_.data();
    d.bond_offset = bond_offset_.data();
    d.bond_other = bond_other_.data();
    d.trap_start = trap_start_.data();
    d.trap_node = trap_node_.data();
    d.trap_target = trap_target_.data();
    d.trap_k = trap_k_.data();
    d.cell_start = cell_start_.data();
    d.cell_fill = cell_fill_.data();
    d.member_cell = member_cell_.data();
    d.sorted_member = sorted_member_.data();
    d.sorted_node = sorted_node_.data();
    d.sorted = sorted_.data();
    d.x_build = x_build_.data();
    d.row_count = row_count_.data();
    d.row_node = row_node_.data();
    d.row_touch = row_touch_.data();
    d.scan_partial = scan_partial_.data();
    d.run = run_.data();
    d.build = build_.data();
    d.params = params_.data();
    return d;
  }

  Device dev_;
  std::string name_;
  R skin_;
  std::uint32_t row_capacity_;
  std::uint32_t nodes_ = 0, members_ = 0, cell_capacity_ = 0, trap_groups_ = 0, spring_entries_ = 0,
                fixed_count_ = 0;
  R max_radius_ = 0;
  int parity_ = 0;  // x_[parity_] holds the current positions
  bool built_ = false, list_excludes_ = false;
  std::vector<Vec3<R>> external_host_;      // what external_ holds, to upload only changes
  std::vector<std::uint32_t> trap_layout_;  // group starts and nodes of the uploaded traps
  Buffer<Vec3<R>> x_[2], v_, contact_, trap_, external_, trap_target_, x_build_, reaction_,
      explicit_;
  Buffer<Move<R>> moves_;
  Buffer<R> radius_, scale_, spring_rest_, spring_k_, trap_k_, row_touch_;
  Buffer<std::uint8_t> fixed_, is_particle_;
  Buffer<std::uint32_t> particles_, fixed_slot_, spring_offset_, spring_other_, bond_offset_,
      bond_other_, trap_start_, trap_node_, cell_start_, cell_fill_, member_cell_, sorted_member_,
      sorted_node_, row_count_, row_node_, scan_partial_;
  Buffer<SortedParticle<R>> sorted_;
  Buffer<RunCounters> run_;
  Buffer<BuildState<R>> build_;
  Buffer<CycleConstants<R>> params_;
  // The overdamped step runs where the device's memory is the host's (explicit_forces); its
  // springs and drag are taken at load_step.
  static constexpr bool host_step = requires(Device & dv, const CycleData<R>& d) {
    dv.explicit_forces(d, 0);
  };
  std::optional<OverdampedStep> overdamped_;
  Units units_;
  std::vector<Vec3d> solved_, force_, step_;  // the overdamped step's positions, forces, steps
};

}  // namespace tsg::cuda
