// The one interface every backend implements (reference, cpu, cuda). A backend owns its own copy
// of the state in its own precision and memory; Simulation drives it.
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/environment.h"
#include "core/external.h"
#include "core/system.h"

namespace tsg {

struct RunStatus {
  static constexpr std::uint32_t no_node = std::numeric_limits<std::uint32_t>::max();
  std::uint64_t cycles_done = 0;
  std::uint64_t contacts = 0;               // touching particle pairs, summed over the cycles
  std::uint64_t capped_contacts = 0;        // of those, the ones whose force hit the cap
  std::uint64_t neighbour_list_builds = 0;  // backends with a neighbour list: its rebuilds
  std::uint32_t bad_node = no_node;         // first node whose state became NaN/Inf (run stopped;
                                     // lammps: or ran beyond 1e6 diameters, which it cannot bin)
};

// Time spent in one step of the cycle (a kernel), over the runs since the backend was made.
struct StepTime {
  std::string step;
  std::uint64_t launches = 0;
  double seconds = 0;
  double bytes_per_launch = 0;  // the step's compulsory memory traffic; 0 where not modelled
};

// A backend's state in host memory, read and written in place (Python's local snapshot): node
// i's position is the three values at position + 3 i, each `bytes` long (4: float, 8: double),
// likewise its velocity.
struct HostState {
  void* position = nullptr;
  void* velocity = nullptr;
  std::size_t nodes = 0;
  int bytes = 0;
};

// Where a fixed (kinematic) node is now and the velocity it moves with from the next cycle.
struct KinematicMove {
  std::uint32_t node = 0;
  Vec3d position{}, velocity{};
};

class Backend {
 public:
  virtual ~Backend() = default;
  virtual std::string name() const = 0;
  // Machine epsilon of the precision it computes in (for test tolerances and reports).
  virtual double epsilon() const = 0;
  // Where it computes, for reports: "host" or the GPU's name.
  virtual std::string device() const { return "host"; }
  // Per-step times, for backends that measure them (cuda with TSG_CUDA_PROFILE=1); else empty.
  virtual std::vector<StepTime> step_times() const { return {}; }

  // Takes a validated system: nodes, their state and the springs.
  virtual void load(const System& system) = 0;
  virtual void set_external(const ExternalForces& external) = 0;
  virtual NodeState state() const = 0;
  // The state where it lives, when that is host memory (else empty: read state()). What is
  // written there is what the next run starts from; valid until the next call on the backend.
  virtual std::optional<HostState> host_state() { return std::nullopt; }

  // Places fixed nodes and sets the velocity they move with (Simulation checks they are fixed).
  virtual void move_fixed(const std::vector<KinematicMove>& moves) = 0;
  // For each fixed node, in increasing node index: the spring and contact forces it felt, summed
  // over the cycles of the last run (what a clamp holds, what a hand presses with).
  virtual std::vector<Vec3d> fixed_reactions() const = 0;
  // The same springs (count, ends and order) with new rest lengths and constants; positions and
  // velocities are kept.
  virtual void update_springs(const std::vector<Spring>& springs) = 0;

  // Before the first run of the overdamped dynamics since load: the system as it is then (its
  // springs those of the last update_springs). The backends that run that dynamics take what its
  // step needs (a copy of the springs and the drag) here rather than at load, so that a run of
  // the thesis's dynamics does not keep it (280 bytes a node in the swarms); throws
  // ParameterError for a spring network without drag. Others ignore it (their run says why).
  virtual void load_step(const System& system) { (void)system; }

  // Runs cycles first_cycle, first_cycle + 1, ... (the cycle number keys the Brownian forces),
  // stopping early after a cycle that leaves a node non-finite.
  virtual RunStatus run(const Environment& env, std::uint64_t first_cycle,
                        std::uint64_t cycles) = 0;
};

// A fresh backend on each call: for a run that is rebuilt (the viewer's reset) or an experiment
// that needs several simulations.
using BackendFactory = std::function<std::unique_ptr<Backend>()>;

}  // namespace tsg
