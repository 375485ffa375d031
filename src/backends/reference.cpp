#include "backends/reference.h"

#include <algorithm>
#include <optional>
#include <stdexcept>
#include <utility>
#include <vector>

#include "backends/overdamped.h"
#include "core/cycle_constants.h"
#include "core/physics.h"

namespace tsg {
namespace {

using NodePair = std::pair<std::uint32_t, std::uint32_t>;
NodePair ordered(std::uint32_t i, std::uint32_t j) {
  return i < j ? NodePair{i, j} : NodePair{j, i};
}

class ReferenceBackend final : public Backend {
 public:
  std::string name() const override { return "reference"; }
  double epsilon() const override { return std::numeric_limits<double>::epsilon(); }

  void load(const System& system) override {
    system_ = system;
    force_.assign(system.nodes.size(), {});
    trap_.assign(system.nodes.size(), {});
    step_.assign(system.nodes.size(), {});
    external_ = {};
    bonded_.clear();
    for (const Spring& s : system.springs) bonded_.push_back(ordered(s.a, s.b));
    std::sort(bonded_.begin(), bonded_.end());
    fixed_count_ = std::size_t(std::count(system.nodes.fixed.begin(), system.nodes.fixed.end(), 1));
    reactions_.assign(fixed_count_, {});
    overdamped_.reset();
  }

  void load_step(const System& system) override {
    overdamped_.emplace();
    overdamped_->load(system);
  }

  void set_external(const ExternalForces& external) override { external_ = external; }

  NodeState state() const override { return {system_.nodes.position, system_.nodes.velocity}; }
  std::optional<HostState> host_state() override {
    static_assert(sizeof(Vec3d) == 3 * sizeof(double));
    return HostState{system_.nodes.position.data(), system_.nodes.velocity.data(),
                     system_.nodes.size(), int(sizeof(double))};
  }

  void move_fixed(const std::vector<KinematicMove>& moves) override {
    for (const KinematicMove& m : moves) {
      system_.nodes.position[m.node] = m.position;
      system_.nodes.velocity[m.node] = m.velocity;
    }
  }

  std::vector<Vec3d> fixed_reactions() const override { return reactions_; }

  void update_springs(const std::vector<Spring>& springs) override {
    system_.springs = springs;
    if (overdamped_) overdamped_->update_springs(springs);
  }

  RunStatus run(const Environment& env, std::uint64_t first_cycle, std::uint64_t cycles) override {
    RunStatus status;
    reactions_.assign(fixed_count_, {});
    for (std::uint64_t c = 0; c < cycles; ++c) {
      cycle(env, first_cycle + c, status);
      ++status.cycles_done;
      if (status.bad_node != RunStatus::no_node) break;
    }
    return status;
  }

 private:
  bool bonded(std::uint32_t i, std::uint32_t j) const {
    return std::binary_search(bonded_.begin(), bonded_.end(), ordered(i, j));
  }

  void cycle(const Environment& env, std::uint64_t cycle, RunStatus& status) {
    Nodes& n = system_.nodes;
    const std::size_t count = n.size();
    std::fill(force_.begin(), force_.end(), Vec3d{});

    // The overdamped step sums the free nodes' springs itself (implicitly): here only the
    // fixed ones', for their reactions.
    const bool overdamped = env.overdamped();
    for (const Spring& s : system_.springs) {
      if (!overdamped || n.fixed[s.a])
        force_[s.a] += spring_force(n.position[s.a], n.position[s.b], s.rest, s.k_a);
      if (!overdamped || n.fixed[s.b])
        force_[s.b] += spring_force(n.position[s.b], n.position[s.a], s.rest, s.k_b);
    }

    for (std::uint32_t i = 0; i < count; ++i) {
      if (n.kind[i] != NodeKind::particle) continue;
      for (std::uint32_t j = i + 1; j < count; ++j) {
        if (n.kind[j] != NodeKind::particle || (n.fixed[i] && n.fixed[j])) continue;
        if (env.exclude_bonded_contacts && bonded(i, j)) continue;
        bool touching = false, capped = false;
        const Vec3d f = contact_force(
            n.position[i], n.position[j], i, j, n.radius[i] + n.radius[j],
            pair_strength(env.collision_strength, n.contact_scale[i], n.contact_scale[j]),
            env.contact_force_cap, touching, capped);
        if (!touching) continue;
        force_[i] += f;
        force_[j] -= f;
        ++status.contacts;
        status.capped_contacts += capped;
      }
    }

    std::fill(trap_.begin(), trap_.end(), Vec3d{});
    for (const Trap& t : external_.traps)
      trap_[t.node] += trap_force(n.position[t.node], t.target, t.stiffness);

    const CycleConstants<double> c = cycle_constants<double>(env);
    if (overdamped) return overdamped_cycle(env, cycle, c, status);
    std::size_t fixed_slot = 0;
    for (std::uint32_t i = 0; i < count; ++i) {
      step_node(n.position[i], n.velocity[i], force_[i],
                n.fixed[i] ? &reactions_[fixed_slot++] : nullptr, c.keep, [&](Vec3d& f) {
                  add_outside(
                      f, trap_[i], c.gravity, !external_.force.empty(),
                      [&] { return external_.force[i]; }, c.kick > 0,
                      [&] { return brownian_kick(c.seed, i, cycle, c.kick); });
                });
      if (status.bad_node == RunStatus::no_node &&
          !(is_finite(n.position[i]) && is_finite(n.velocity[i])))
        status.bad_node = i;
    }
  }

  // Free nodes: the forces from outside beside their contacts, then one overdamped step;
  // fixed nodes: their reactions, then their kinematic move.
  void overdamped_cycle(const Environment& env, std::uint64_t cycle,
                        const CycleConstants<double>& c, RunStatus& status) {
    Nodes& n = system_.nodes;
    for (std::uint32_t i = 0; i < n.size(); ++i)
      if (!n.fixed[i])
        add_outside(
            force_[i], trap_[i], c.gravity, !external_.force.empty(),
            [&] { return external_.force[i]; }, false, [] { return Vec3d{}; });
    const std::uint32_t bad = step().step(overdamped_constants(env, system_.units), cycle,
                                          n.position, force_, step_);
    std::size_t fixed_slot = 0;
    for (std::uint32_t i = 0; i < n.size(); ++i) {
      if (n.fixed[i])
        step_node(n.position[i], n.velocity[i], force_[i], &reactions_[fixed_slot++], c.keep,
                  [](Vec3d&) {});
      else
        n.velocity[i] = step_[i];
    }
    status.bad_node = std::min(status.bad_node, bad);
  }

  OverdampedStep& step() {
    if (!overdamped_)
      throw std::logic_error("reference backend: an overdamped run before load_step");
    return *overdamped_;
  }

  System system_;
  std::optional<OverdampedStep> overdamped_;  // from load_step
  std::vector<Vec3d> step_;                   // per node: the overdamped step's displacement
  ExternalForces external_;
  std::vector<Vec3d> force_, trap_;  // per node: other nodes' forces; traps
  std::vector<NodePair> bonded_;
  std::size_t fixed_count_ = 0;
  std::vector<Vec3d> reactions_;  // per fixed node, over the last run
};

}  // namespace

std::unique_ptr<Backend> make_reference_backend() { return std::make_unique<ReferenceBackend>(); }

}  // namespace tsg
