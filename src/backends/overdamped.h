// The overdamped dynamics' step (docs/model.md), shared by the reference, cpu and lammps
// backends: each connected spring network of free nodes (a component: an object, or objects
// joined by joints) is advanced by one semi-implicit step
//
//     (Gamma / dt + Theta K(x)) dx = F_springs(x) + F_explicit + xi
//
// with Gamma the nodes' drag coefficients, K the springs linearised at the current shape, Theta
// the implicitness of each row (the environment's for a node with drag, 1 for an anchor), and
// xi the thermal force of variance 2 kT gamma_i / dt per component. Springs are summed here in
// double; contacts, traps, hands and constant forces arrive as F_explicit from the backend's
// cycle. Components are independent and solved in parallel, each by a block factorisation
// (backends/block_factor.h) whose pattern is analysed once: LDL^T where row factors make the
// matrix symmetric (the forces have an energy after scaling), LU otherwise. With Newton's
// iterations a network that turned little solves its first system with the factorisation of
// its last step's iteration (overdamped.cpp: calm_correction).
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "core/cycle_constants.h"
#include "core/system.h"

namespace tsg {

class OverdampedStep {
 public:
  OverdampedStep();
  ~OverdampedStep();
  OverdampedStep(OverdampedStep&&) noexcept;
  OverdampedStep& operator=(OverdampedStep&&) noexcept;

  // The springs, nodes and drag of the system; throws ParameterError for a component with no
  // drag at all (nothing would hold it). Components are found and analysed at the first step.
  void load(const System& system);
  void load(const std::vector<Spring>& springs, const std::vector<std::uint8_t>& fixed,
            const std::vector<double>& drag_length);
  // New rest lengths and constants (same springs).
  void update_springs(const std::vector<Spring>& springs);

  // One step: x holds every node's position (free ones are advanced, fixed ones only read), f
  // the explicit forces on the free nodes; dx receives each free node's displacement. Returns
  // the first node of a component whose solve failed or left it non-finite, else
  // RunStatus-style no_node (UINT32_MAX). Components are shared among `threads` threads.
  // `solve`, when not null, marks the components this step solves (the others are left as they
  // are: another process solves them).
  std::uint32_t step(const OverdampedConstants& c, std::uint64_t cycle, std::vector<Vec3d>& x,
                     const std::vector<Vec3d>& f, std::vector<Vec3d>& dx, int threads = 1,
                     const std::vector<std::uint8_t>* solve = nullptr);

  // The next step starts every network from its own matrix, none from a factorisation of an
  // earlier step (with Newton's iterations, a calm network's step starts from its last one's):
  // where networks move between processes (the lammps backend's ranks), so that the result
  // does not depend on which one solves them.
  void forget();

  // The components (found now if not yet; throws as load says): each node's (no_component for
  // a fixed node) and each component's number of free nodes.
  static constexpr std::uint32_t no_component = UINT32_MAX;
  const std::vector<std::uint32_t>& component_of();
  std::vector<std::size_t> component_sizes();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tsg
