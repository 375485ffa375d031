// A running simulation: a system on a backend, the environment, external forces and the cycle
// counter. Parameters are checked on the way in; a numerical blow-up is reported, never silent.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "core/backend.h"

namespace tsg {

struct RunReport {
  std::uint64_t cycles = 0;
  std::uint64_t contacts = 0;
  std::uint64_t capped_contacts = 0;
  std::uint64_t neighbour_list_builds = 0;
};

class Simulation {
 public:
  // Validates the system and the environment (ParameterError) and loads the backend.
  Simulation(System system, std::unique_ptr<Backend> backend, Environment env = {});
  // The same with a system that outlives the simulation (a scene's): read where it is, not
  // copied, until a spring changes (set_rest_lengths, set_spring_constants take a copy then).
  // A 10^8-node scene's system is 36 GB: its run holds one copy, not two.
  Simulation(std::reference_wrapper<const System> system, std::unique_ptr<Backend> backend,
             Environment env = {});

  // As loaded, with the springs' changes since (the nodes' state is the backend's: state()).
  const System& system() const { return *system_; }
  const Backend& backend() const { return *backend_; }
  const Environment& environment() const { return env_; }
  void set_environment(const Environment& env);  // validated; takes effect at the next cycle
  std::uint64_t cycle() const { return cycle_; }
  // Goes on from a run that stopped at `cycle` (a restart file: the system given to the
  // constructor holds that run's state). The Brownian forces are keyed by the cycle, so the run
  // continues as the stopped one would have.
  void start_at(std::uint64_t cycle) { cycle_ = cycle; }

  // Constant external force on one node (replaces the previous one).
  void set_force(std::uint32_t node, Vec3d force);
  void clear_forces();
  const std::vector<Vec3d>& forces() const { return external_.force; }  // per node; empty: none
  // Trap springs; the returned handle stays valid until the trap is removed (a removed trap's
  // handle may be given to a later one).
  std::size_t add_trap(std::uint32_t node, Vec3d target, double stiffness);
  void move_trap(std::size_t trap, Vec3d target);
  void set_trap(std::size_t trap, Vec3d target, double stiffness);  // moved and stiffened
  void remove_trap(std::size_t trap);

  // New rest lengths for springs [first, first + rest.size()) (a shape transformation); the
  // nodes keep their positions and velocities and move towards the new shape from the next
  // cycle. Throws ParameterError for a range past the end or a negative or non-finite length.
  void set_rest_lengths(std::size_t first, const std::vector<double>& rest);
  // Live tuning: every spring end of `role` on a node of `object` feels `k` from the next cycle
  // (e.g. one filament's k_aa). Returns how many ends changed; throws ParameterError for k < 0
  // or non-finite.
  std::size_t set_spring_constants(std::uint32_t object, SpringRole role, double k);
  // The same for several objects and roles at once, in one pass over the springs (every
  // filament of a swarm).
  std::size_t set_spring_constants(const std::vector<std::uint32_t>& objects,
                                   const std::vector<SpringRole>& roles, double k);

  // Kinematic nodes (Nodes::fixed): where they are now and the velocity they move with each
  // cycle until the next call. Throws ParameterError for a node that is not fixed or a
  // non-finite value.
  void move_fixed(const std::vector<KinematicMove>& moves);
  // The fixed nodes in increasing index, and the spring + contact force each felt, summed
  // over the cycles of the last run (same order).
  const std::vector<std::uint32_t>& fixed_nodes() const { return fixed_nodes_; }
  std::vector<Vec3d> fixed_reactions() const { return backend_->fixed_reactions(); }

  // Runs `cycles` cycles. Throws NumericalError naming the first bad node and the cycle if the
  // state becomes NaN/Inf; the simulation then stays at that cycle.
  RunReport run(std::uint64_t cycles);

  NodeState state() const { return backend_->state(); }
  // The backend's state in place, where it is in host memory (Backend::host_state).
  std::optional<HostState> host_state() { return backend_->host_state(); }

 private:
  void check_node(std::uint32_t node) const;
  System& own_system();  // the system to change: a copy of a borrowed one, taken once

  std::unique_ptr<System> owned_;  // empty while the system is borrowed
  const System* system_;
  std::unique_ptr<Backend> backend_;
  Environment env_;
  ExternalForces external_;
  std::vector<std::optional<Trap>> traps_;  // by handle; removed traps leave an empty slot
  std::vector<std::uint32_t> fixed_nodes_;
  bool external_dirty_ = false;
  bool step_loaded_ = false;  // Backend::load_step, at the first overdamped run
  std::uint64_t cycle_ = 0;
};

}  // namespace tsg
