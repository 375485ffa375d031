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
#include <functional>
#include <memory>
#include <utility>
#include <vector>

#include "core/cycle_constants.h"
#include "core/system.h"

namespace tsg {

// Each node's spring network (a component: free nodes joined by springs, fixed nodes belong to
// none), numbered in order of their lowest node; `ends(s)` gives spring s's two nodes. With
// the drag: throws ParameterError for a network with no drag at all (nothing would hold it).
constexpr std::uint32_t no_component = UINT32_MAX;
using EndsOf = std::function<std::pair<std::uint32_t, std::uint32_t>(std::size_t)>;
std::vector<std::uint32_t> spring_networks(const std::vector<std::uint8_t>& fixed,
                                           std::size_t springs, const EndsOf& ends);
std::vector<std::uint32_t> spring_networks(const std::vector<std::uint8_t>& fixed,
                                           const std::vector<double>& drag_length,
                                           std::size_t springs, const EndsOf& ends);

class OverdampedStep {
 public:
  OverdampedStep();
  ~OverdampedStep();
  OverdampedStep(OverdampedStep&&) noexcept;
  OverdampedStep& operator=(OverdampedStep&&) noexcept;

  // The springs, nodes and drag of the system; throws ParameterError for a network with no drag
  // (spring_networks). Networks are found and analysed at the first step. `ids`: each node's
  // id in the whole system, for its thermal forces and in messages, where these nodes are a
  // part of it (the lammps backend's ranks each hold the networks they solve); empty: its
  // index. A network steps as it would in the whole system, bit for bit, as long as its nodes
  // and springs keep their order.
  void load(const System& system);
  void load(std::vector<Spring> springs, std::vector<std::uint8_t> fixed,
            std::vector<double> drag_length, std::vector<std::uint32_t> ids = {});
  // New rest lengths and constants (same springs).
  void update_springs(const std::vector<Spring>& springs);

  // One step: x holds every node's position (free ones are advanced, fixed ones only read), f
  // the explicit forces on the free nodes; dx receives each free node's displacement. Returns
  // the id of the first node of a network whose solve failed or left it non-finite, else
  // RunStatus-style no_node (UINT32_MAX). Networks are shared among `threads` threads.
  std::uint32_t step(const OverdampedConstants& c, std::uint64_t cycle, std::vector<Vec3d>& x,
                     const std::vector<Vec3d>& f, std::vector<Vec3d>& dx, int threads = 1);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tsg
