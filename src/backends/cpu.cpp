#include "backends/cpu.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "core/adjacency.h"
#include "core/cell_grid.h"
#include "core/physics.h"

namespace tsg {
namespace {

template <class R>
class CpuBackend final : public Backend {
 public:
  explicit CpuBackend(int threads) : threads_(threads > 0 ? threads : omp_get_max_threads()) {}

  std::string name() const override {
    return std::is_same_v<R, float> ? "cpu" : "cpu (double)";
  }
  double epsilon() const override { return std::numeric_limits<R>::epsilon(); }

  void load(const System& system) override {
    const Nodes& n = system.nodes;
    const std::size_t count = n.size();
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
    particles_.clear();
    max_radius_ = 0;
    for (std::uint32_t i = 0; i < count; ++i)
      if (n.kind[i] == NodeKind::particle) {
        particles_.push_back(i);
        max_radius_ = std::max(max_radius_, radius_[i]);
      }
    springs_ = SpringAdjacency<R>::build(system.springs, count);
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

  RunStatus run(const Environment& env, std::uint64_t first_cycle,
                std::uint64_t cycles) override {
    RunStatus status;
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
  struct TrapR {
    std::uint32_t node;
    Vec3<R> target;
    R k;
  };

  // Sorted cell list of the particles, then every particle gathers its contact forces.
  void contacts(const Environment& env, RunStatus& status) {
    const std::size_t members = particles_.size();
    R lo[3] = {std::numeric_limits<R>::max(), std::numeric_limits<R>::max(),
               std::numeric_limits<R>::max()};
    R hi[3] = {std::numeric_limits<R>::lowest(), std::numeric_limits<R>::lowest(),
               std::numeric_limits<R>::lowest()};
#pragma omp parallel for num_threads(threads_) schedule(static) \
    reduction(min : lo[:3]) reduction(max : hi[:3])
    for (std::size_t m = 0; m < members; ++m) {
      const Vec3<R> p = x_[particles_[m]];
      lo[0] = std::min(lo[0], p.x), lo[1] = std::min(lo[1], p.y), lo[2] = std::min(lo[2], p.z);
      hi[0] = std::max(hi[0], p.x), hi[1] = std::max(hi[1], p.y), hi[2] = std::max(hi[2], p.z);
    }
    // Cells a little wider than the largest diameter: the margin covers the rounding of the
    // cell coordinate at these magnitudes, so a touching pair is never two cells apart.
    const R eps = std::numeric_limits<R>::epsilon();
    R magnitude = 0;
    for (int a = 0; a < 3; ++a) magnitude = std::max({magnitude, std::abs(lo[a]), std::abs(hi[a])});
    const R cell = R(2) * max_radius_ * (R(1) + R(16) * eps) + R(16) * eps * magnitude;
    const GridGeometry<R> grid = make_grid_geometry<R>({lo[0], lo[1], lo[2]},
                                                       {hi[0], hi[1], hi[2]}, cell, 2 * members);

    cell_of_.resize(members);
#pragma omp parallel for num_threads(threads_) schedule(static)
    for (std::size_t m = 0; m < members; ++m) cell_of_[m] = grid.cell_of(x_[particles_[m]]);
    sort_into_cells(cell_of_, grid.cell_count(), cells_);

    sorted_x_.resize(members);
    sorted_node_.resize(members);
#pragma omp parallel for num_threads(threads_) schedule(static)
    for (std::size_t k = 0; k < members; ++k) {
      const std::uint32_t node = particles_[cells_.member[k]];
      sorted_node_[k] = node;
      sorted_x_[k] = x_[node];
    }

    const R strength = R(env.collision_strength), cap = R(env.contact_force_cap);
    const bool exclude = env.exclude_bonded_contacts;
    std::uint64_t touching_pairs = 0, capped_pairs = 0;
#pragma omp parallel for num_threads(threads_) schedule(static) \
    reduction(+ : touching_pairs, capped_pairs)
    for (std::size_t k = 0; k < members; ++k) {
      const std::uint32_t i = sorted_node_[k];
      const Vec3<R> xi = sorted_x_[k];
      const R ri = radius_[i];
      std::int32_t c[3];
      grid.coords(xi, c);
      Vec3<R> f{};
      for_each_neighbour_cell(grid, c, [&](std::uint32_t cell) {
        for (std::uint32_t s = cells_.start[cell]; s < cells_.start[cell + 1]; ++s) {
          const std::uint32_t j = sorted_node_[s];
          if (j == i) continue;
          bool touching, capped;
          const Vec3<R> fij = contact_force(xi, sorted_x_[s], i, j, ri + radius_[j], strength,
                                            cap, touching, capped);
          if (!touching || (exclude && springs_.joined(i, j))) continue;
          f += fij;
          if (i < j) {
            ++touching_pairs;
            capped_pairs += capped;
          }
        }
      });
      contact_[i] = f;
    }
    status.contacts += touching_pairs;
    status.capped_contacts += capped_pairs;
  }

  // Forces on every node and the thesis's update, into x_next_; returns the first bad node.
  std::uint32_t integrate_all(const Environment& env, std::uint64_t cycle) {
    const std::size_t count = x_.size();
    const R keep = R(1) - R(env.drag);
    const R kick = brownian_half_width(R(env.temperature), R(env.drag));
    const Vec3<R> gravity(env.gravity);
    const bool has_external = !external_.empty();
    const std::uint64_t seed = env.seed;
    std::uint32_t bad = RunStatus::no_node;
#pragma omp parallel for num_threads(threads_) schedule(static) reduction(min : bad)
    for (std::size_t n = 0; n < count; ++n) {
      const std::uint32_t i = std::uint32_t(n);
      if (fixed_[i]) {
        x_next_[i] = x_[i];
        v_[i] = {};
        continue;
      }
      const Vec3<R> xi = x_[i];
      Vec3<R> f = contact_[i] + trap_[i] + gravity;
      for (std::uint32_t e = springs_.offset[i]; e < springs_.offset[i + 1]; ++e)
        f += spring_force(xi, x_[springs_.other[e]], springs_.rest[e], springs_.k[e]);
      if (has_external) f += external_[i];
      if (kick > 0) f += brownian_kick(seed, i, cycle, kick);
      Vec3<R> x = xi, v = v_[i];
      integrate(x, v, f, keep);
      x_next_[i] = x;
      v_[i] = v;
      if (!(is_finite(x) && is_finite(v))) bad = std::min(bad, i);
    }
    return bad;
  }

  int threads_;
  std::vector<Vec3<R>> x_, x_next_, v_, contact_, trap_, external_;
  std::vector<R> radius_;
  std::vector<std::uint8_t> fixed_;
  std::vector<std::uint32_t> particles_;
  R max_radius_ = 0;
  SpringAdjacency<R> springs_;
  std::vector<TrapR> traps_;
  // Cell list scratch, rebuilt every cycle.
  std::vector<std::uint32_t> cell_of_;
  CellList cells_;
  std::vector<Vec3<R>> sorted_x_;
  std::vector<std::uint32_t> sorted_node_;
};

}  // namespace

template <class R>
std::unique_ptr<Backend> make_cpu_backend(int threads) {
  return std::make_unique<CpuBackend<R>>(threads);
}

template std::unique_ptr<Backend> make_cpu_backend<float>(int);
template std::unique_ptr<Backend> make_cpu_backend<double>(int);

}  // namespace tsg
