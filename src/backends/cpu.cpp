#include "backends/cpu.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <string>
#include <type_traits>
#include <vector>

#include "backends/cpu_lanes.h"
#include "core/adjacency.h"
#include "core/cell_grid.h"
#include "core/error.h"
#include "core/neighbour_list.h"
#include "core/physics.h"

namespace tsg {
namespace {

// The Brownian kicks of nodes [first, first + n) for one cycle, into out[0, n), in a loop of
// its own so that it vectorises (Philox is integer multiplies).
template <class R>
void brownian_kicks(Vec3<R>* out, std::uint32_t first, std::uint32_t n, std::uint64_t seed,
                    std::uint64_t cycle, R half_width) {
#pragma omp simd
  for (std::uint32_t j = 0; j < n; ++j) out[j] = brownian_kick(seed, first + j, cycle, half_width);
}

// Threads for `threads` = 0: all cores, except for small systems, where waking the other
// threads costs more than they save. Where the cost crosses over depends on how waiting
// threads wait (measured on 2 cores, docs/performance.md): spinning (OpenMP's default) pays
// from about 250 nodes, sleeping (OMP_WAIT_POLICY=passive, which the tests and the viewer
// use) only from about 10,000.
int automatic_threads(std::size_t nodes) {
  const char* policy = std::getenv("OMP_WAIT_POLICY");
  const bool passive = policy && (policy[0] == 'p' || policy[0] == 'P');
  return nodes < (passive ? 10000u : 256u) ? 1 : omp_get_max_threads();
}

template <class R>
class CpuBackend final : public Backend {
 public:
  CpuBackend(int threads, double skin, bool lanes)
      : requested_threads_(threads),
        skin_(R(skin)),
        lanes_(lanes && std::is_same_v<R, float> && cpu_lanes_supported()) {}

  std::string name() const override { return std::is_same_v<R, float> ? "cpu" : "cpu (double)"; }
  double epsilon() const override { return std::numeric_limits<R>::epsilon(); }
  std::string device() const override { return lanes_ ? "host, AVX-512 lanes" : "host"; }

  void load(const System& system) override {
    const Nodes& n = system.nodes;
    const std::size_t count = n.size();
    threads_ = requested_threads_ > 0 ? requested_threads_ : automatic_threads(count);
    x_.resize(count);
    v_.resize(count);
    radius_.resize(count);
    for (std::size_t i = 0; i < count; ++i) {
      x_[i] = Vec3<R>(n.position[i]);
      v_[i] = Vec3<R>(n.velocity[i]);
      radius_[i] = R(n.radius[i]);
    }
    x_next_.assign(count, {});
    contact_.assign(count, {});
    trap_.assign(count, {});
    external_.clear();
    fixed_ = n.fixed;
    fixed_slot_.assign(count, 0);
    std::uint32_t fixed_count = 0;
    for (std::size_t i = 0; i < count; ++i)
      if (fixed_[i]) fixed_slot_[i] = fixed_count++;
    reaction_.assign(fixed_count, {});
    fixed_in_slice_.assign((count + SpringSlices::lanes - 1) / SpringSlices::lanes, 0);
    for (std::size_t i = 0; i < count; ++i)
      if (fixed_[i]) fixed_in_slice_[i / SpringSlices::lanes] = 1;
    scale_.resize(count);
    scaled_contacts_ = false;
    for (std::size_t i = 0; i < count; ++i) {
      scale_[i] = R(n.contact_scale[i]);
      scaled_contacts_ = scaled_contacts_ || n.contact_scale[i] != 1.0;
    }
    particles_.clear();
    is_particle_.assign(count, 0);
    max_radius_ = 0;
    for (std::uint32_t i = 0; i < count; ++i)
      if (n.kind[i] == NodeKind::particle) {
        particles_.push_back(i);
        is_particle_[i] = 1;
        max_radius_ = std::max(max_radius_, radius_[i]);
      }
    x_build_.assign(count, {});
    rebuild_ = true;
    set_springs(system.springs);
  }

  void set_external(const ExternalForces& e) override {
    external_.clear();
    if (!e.force.empty()) {
      external_.resize(x_.size());
      for (std::size_t i = 0; i < x_.size(); ++i) external_[i] = Vec3<R>(e.force[i]);
    }
    traps_.clear();
    for (const Trap& t : e.traps) traps_.push_back({t.node, Vec3<R>(t.target), R(t.stiffness)});
  }

  NodeState state() const override {
    NodeState s;
    s.position.resize(x_.size());
    s.velocity.resize(x_.size());
    for (std::size_t i = 0; i < x_.size(); ++i) {
      s.position[i] = Vec3d(x_[i]);
      s.velocity[i] = Vec3d(v_[i]);
    }
    return s;
  }

  void move_fixed(const std::vector<KinematicMove>& moves) override {
    const R trigger = R(0.45) * skin_;
    for (const KinematicMove& m : moves) {
      x_[m.node] = Vec3<R>(m.position);
      v_[m.node] = Vec3<R>(m.velocity);
      const Vec3<R> d = x_[m.node] - x_build_[m.node];
      if (is_particle_[m.node] && !(dot(d, d) < trigger * trigger)) rebuild_ = true;
    }
  }

  std::vector<Vec3d> fixed_reactions() const override {
    std::vector<Vec3d> r(reaction_.size());
    for (std::size_t i = 0; i < r.size(); ++i) r[i] = Vec3d(reaction_[i]);
    return r;
  }

  void update_springs(const std::vector<Spring>& springs) override { set_springs(springs); }

  RunStatus run(const Environment& env, std::uint64_t first_cycle, std::uint64_t cycles) override {
    RunStatus status;
    std::fill(reaction_.begin(), reaction_.end(), Vec3<R>{});
    for (std::uint64_t c = 0; c < cycles; ++c) {
      if (max_radius_ > 0) contacts(env, status);
      for (const TrapR& t : traps_) trap_[t.node] += trap_force(x_[t.node], t.target, t.k);
      status.bad_node = integrate_all(env, first_cycle + c);
      for (const TrapR& t : traps_) trap_[t.node] = {};
      std::swap(x_, x_next_);
      ++status.cycles_done;
      if (status.bad_node != RunStatus::no_node) break;
    }
    return status;
  }

 private:
  struct ThreadList {  // the rows one thread lists
    std::vector<std::uint32_t> node;
    std::vector<R> touch;
  };
  struct TrapR {
    std::uint32_t node;
    Vec3<R> target;
    R k;
  };

  // Contact forces from the neighbour list, rebuilt when a particle has moved far enough that
  // a pair outside the list could touch, or when the bonded-pair exclusion changed.
  void contacts(const Environment& env, RunStatus& status) {
    if (rebuild_ || env.exclude_bonded_contacts != list_excludes_bonded_) {
      build_neighbour_list(env.exclude_bonded_contacts);
      ++status.neighbour_list_builds;
    }
    const R strength = R(env.collision_strength), cap = R(env.contact_force_cap);
    const std::size_t rows = sorted_node_.size();
    std::uint64_t touching_pairs = 0, capped_pairs = 0;
#pragma omp parallel for num_threads(threads_) schedule(static) \
    reduction(+ : touching_pairs, capped_pairs)
    for (std::size_t k = 0; k < rows; ++k) {
      const std::uint32_t i = sorted_node_[k];
      const Vec3<R> xi = x_[i];
      Vec3<R> f{};
      for (std::uint32_t e = list_start_[k]; e < list_start_[k + 1]; ++e) {
        const std::uint32_t j = list_node_[e];
        bool touching, capped;
        const R s = scaled_contacts_ ? pair_strength(strength, scale_[i], scale_[j]) : strength;
        f += contact_force(xi, x_[j], i, j, list_touch_[e], s, cap, touching, capped);
        if (touching && i < j) {
          ++touching_pairs;
          capped_pairs += capped;
        }
      }
      contact_[i] = f;
    }
    status.contacts += touching_pairs;
    status.capped_contacts += capped_pairs;
  }

  // Verlet neighbour list from the sorted cell list: for every particle, in cell order, the
  // particles closer than (sum of radii + skin). It stays complete while no particle has moved
  // more than skin / 2 since the build; the rebuild is triggered at 0.45 skin, leaving a margin
  // for rounding.
  void build_neighbour_list(bool exclude_bonded) {
    const std::size_t members = particles_.size();
    R lo[3] = {std::numeric_limits<R>::max(), std::numeric_limits<R>::max(),
               std::numeric_limits<R>::max()};
    R hi[3] = {std::numeric_limits<R>::lowest(), std::numeric_limits<R>::lowest(),
               std::numeric_limits<R>::lowest()};
#pragma omp parallel for num_threads(threads_) schedule(static) reduction(min       \
                                                                          : lo[:3]) \
    reduction(max                                                                   \
              : hi[:3])
    for (std::size_t m = 0; m < members; ++m) {
      const Vec3<R> p = x_[particles_[m]];
      lo[0] = std::min(lo[0], p.x), lo[1] = std::min(lo[1], p.y), lo[2] = std::min(lo[2], p.z);
      hi[0] = std::max(hi[0], p.x), hi[1] = std::max(hi[1], p.y), hi[2] = std::max(hi[2], p.z);
    }
    const GridGeometry<R> grid = neighbour_list_grid<R>(
        {lo[0], lo[1], lo[2]}, {hi[0], hi[1], hi[2]}, max_radius_, skin_, members);

    cell_of_.resize(members);
#pragma omp parallel for num_threads(threads_) schedule(static)
    for (std::size_t m = 0; m < members; ++m) cell_of_[m] = grid.cell_of(x_[particles_[m]]);
    sort_into_cells(cell_of_, grid.cell_count(), cells_);

    sorted_.resize(members);
    sorted_node_.resize(members);
#pragma omp parallel for num_threads(threads_) schedule(static)
    for (std::size_t k = 0; k < members; ++k) {
      const std::uint32_t node = particles_[cells_.member[k]];
      sorted_node_[k] = node;
      sorted_[k] = {x_[node], radius_[node]};
      x_build_[node] = x_[node];
    }

    // Each thread lists a contiguous block of rows into its own buffer; the buffers are then
    // joined in row order. A row's entries (and so every force sum) do not depend on the
    // thread count.
    const ListSource<R> src{
        grid,          cells_.start.data(),    sorted_.data(),        sorted_node_.data(),
        fixed_.data(), springs_.offset.data(), springs_.other.data(), skin_,
        exclude_bonded};
    const int threads = threads_;
    thread_lists_.resize(std::size_t(threads));
    list_start_.resize(members + 1);
#pragma omp parallel num_threads(threads)
    {
      const int t = omp_get_thread_num();
      const std::size_t k0 = members * std::size_t(t) / std::size_t(threads);
      const std::size_t k1 = members * std::size_t(t + 1) / std::size_t(threads);
      ThreadList& out = thread_lists_[std::size_t(t)];
      out.node.clear();
      out.touch.clear();
      for (std::size_t k = k0; k < k1; ++k) {
        list_start_[k] = std::uint32_t(out.node.size());  // local offset, made global below
        for_each_listed(src, std::uint32_t(k), [&](std::uint32_t node, R touch) {
          out.node.push_back(node);
          out.touch.push_back(touch);
        });
      }
#pragma omp barrier
      std::size_t base = 0;
      for (int u = 0; u < t; ++u) base += thread_lists_[std::size_t(u)].node.size();
      for (std::size_t k = k0; k < k1; ++k) list_start_[k] += std::uint32_t(base);
#pragma omp single
      {
        std::size_t total = 0;
        for (const ThreadList& l : thread_lists_) total += l.node.size();
        list_node_.resize(total);
        list_touch_.resize(total);
        list_start_[members] = std::uint32_t(total);
      }
      std::copy(out.node.begin(), out.node.end(), list_node_.begin() + std::ptrdiff_t(base));
      std::copy(out.touch.begin(), out.touch.end(), list_touch_.begin() + std::ptrdiff_t(base));
    }
    rebuild_ = false;
    list_excludes_bonded_ = exclude_bonded;
  }

  // What the update of every node in a cycle shares.
  struct CycleConstants {
    R keep, kick;
    Vec3<R> gravity;
    bool has_external;
  };

  // Forces on every node and the thesis's update, into x_next_; returns the first bad node.
  // Nodes go in blocks of sixteen. Where the processor can (float on AVX-512,
  // backends/cpu_lanes.h) a block of free nodes is updated on sixteen lanes at once, and the
  // springs of any block are gathered so; else node by node, springs by rows. Both sum in the
  // same order and give the same bits.
  std::uint32_t integrate_all(const Environment& env, std::uint64_t cycle) {
    constexpr std::uint32_t lanes = SpringSlices::lanes;
    const std::size_t count = x_.size(), blocks = (count + lanes - 1) / lanes;
    const CycleConstants c{R(1) - R(env.drag), brownian_half_width(R(env.temperature), R(env.drag)),
                           Vec3<R>(env.gravity), !external_.empty()};
    std::uint32_t bad = RunStatus::no_node;
    R moved2 = 0;  // largest squared displacement of a particle since the list was built
    LaneStep lane_step{};
    if constexpr (std::is_same_v<R, float>)
      lane_step = {x_.data(),
                   contact_.data(),
                   trap_.data(),
                   c.has_external ? external_.data() : nullptr,
                   x_build_.data(),
                   is_particle_.data(),
                   x_next_.data(),
                   v_.data(),
                   c.keep,
                   c.gravity,
                   c.kick,
                   env.seed,
                   cycle};
#pragma omp parallel for num_threads(threads_) schedule(static) reduction(min    \
                                                                          : bad) \
    reduction(max                                                                \
              : moved2)
    for (std::size_t b = 0; b < blocks; ++b) {
      const std::uint32_t first = std::uint32_t(b * lanes);
      const std::uint32_t n = std::uint32_t(std::min<std::size_t>(lanes, count - first));
      Vec3<R> kick[lanes], f[lanes];
      if constexpr (std::is_same_v<R, float>) {
        if (lanes_ && n == lanes && !fixed_in_slice_[b]) {  // the whole update in lanes
          step_free_slice(lane_step, slices_, b, bad, moved2);
          continue;
        }
      }
      if (c.kick > 0) brownian_kicks(kick, first, n, env.seed, cycle, c.kick);
      if constexpr (std::is_same_v<R, float>)
        if (lanes_) add_slice_springs(slices_, b, x_.data(), count, contact_.data(), f);
      if (!lanes_)
        for (std::uint32_t j = 0, i = first; j < n; ++j, ++i)
          f[j] = add_springs(contact_[i], x_[i], x_.data(), springs_.other.data(),
                             springs_.rest.data(), springs_.k.data(), springs_.offset[i],
                             springs_.offset[i + 1]);
      for (std::uint32_t j = 0; j < n; ++j) step(first + j, f[j], kick[j], c, bad, moved2);
    }
    const R trigger = R(0.45) * skin_;
    if (!(moved2 < trigger * trigger)) rebuild_ = true;
    return bad;
  }

  // Node i's update once f, what it feels from other nodes, is summed; folds the node into the
  // first bad node and the largest squared move since the list was built.
  void step(std::uint32_t i, Vec3<R> f, Vec3<R> kick, const CycleConstants& c, std::uint32_t& bad,
            R& moved2) {
    Vec3<R> x = x_[i], v = v_[i];
    step_node(x, v, f, fixed_[i] ? &reaction_[fixed_slot_[i]] : nullptr, c.keep, [&](Vec3<R>& g) {
      g += trap_[i] + c.gravity;
      if (c.has_external) g += external_[i];
      if (c.kick > 0) g += kick;
    });
    x_next_[i] = x;
    v_[i] = v;
    if (!(is_finite(x) && is_finite(v))) bad = std::min(bad, i);
    if (is_particle_[i]) {
      const Vec3<R> d = x - x_build_[i];
      moved2 = std::max(moved2, dot(d, d));
    }
  }

  void set_springs(const std::vector<Spring>& springs) {
    springs_ = SpringAdjacency<R>::build(springs, x_.size());
    if constexpr (std::is_same_v<R, float>)
      slices_ = lanes_ ? SpringSlices::build(springs_, x_.size()) : SpringSlices{};
  }

  int requested_threads_, threads_ = 1;
  R skin_;
  bool lanes_;  // float on AVX-512: free nodes updated sixteen at a time (cpu_lanes.h)
  std::vector<Vec3<R>> x_, x_next_, v_, contact_, trap_, external_;
  std::vector<R> radius_;
  std::vector<std::uint8_t> fixed_, is_particle_;
  std::vector<std::uint32_t> fixed_slot_;  // a fixed node's index into reaction_
  std::vector<Vec3<R>> reaction_;
  std::vector<R> scale_;
  bool scaled_contacts_ = false;  // some node's contact scale is not 1
  std::vector<std::uint32_t> particles_;
  R max_radius_ = 0;
  SpringAdjacency<R> springs_;
  SpringSlices slices_;                       // float on AVX-512 only: the same springs sliced
  std::vector<std::uint8_t> fixed_in_slice_;  // whether slice s has a fixed node
  std::vector<TrapR> traps_;
  // Neighbour list: row k lists the neighbours of particle sorted_node_[k] in
  // [list_start_[k], list_start_[k+1]), with the sum of radii of each pair.
  std::vector<std::uint32_t> sorted_node_, list_start_, list_node_;
  std::vector<R> list_touch_;
  std::vector<Vec3<R>> x_build_;  // particle positions when the list was built
  bool rebuild_ = true, list_excludes_bonded_ = false;
  // Scratch of the build.
  std::vector<ThreadList> thread_lists_;
  std::vector<std::uint32_t> cell_of_;
  CellList cells_;
  std::vector<SortedParticle<R>> sorted_;
};

}  // namespace

template <class R>
std::unique_ptr<Backend> make_cpu_backend(int threads, double skin, bool lanes) {
  if (!(skin > 0) || !std::isfinite(skin))
    throw ParameterError("cpu backend: neighbour-list skin must be > 0, got " + number(skin));
  return std::make_unique<CpuBackend<R>>(threads, skin, lanes);
}

template std::unique_ptr<Backend> make_cpu_backend<float>(int, double, bool);
template std::unique_ptr<Backend> make_cpu_backend<double>(int, double, bool);

}  // namespace tsg
