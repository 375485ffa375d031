// Fix tsg/update: the thesis's update (docs/model.md, Eq. 4-5) of every atom once LAMMPS has
// summed the contacts and springs into f (final_integrate): core/physics.h's step_node with the
// forces from outside (traps, gravity, constant forces, Brownian kicks from Philox keyed by the
// global node id and the cycle, so that the result does not depend on the ranks), the fixed
// nodes' kinematic move and their reactions. After a cycle that leaves a node non-finite, or
// farther than `runaway` from the origin (LAMMPS bins space: a domain of ~1e9 diameters it
// cannot bin, and one node far out makes it allocate bins all the way), it stops the run
// (LAMMPS's timeout, as fix halt does).
#pragma once

#include <cstdint>
#include <vector>

#include "core/backend.h"
#include "core/cycle_constants.h"
#include "fix.h"

namespace tsg::lammps {

class FixTsgUpdate final : public LAMMPS_NS::Fix {
 public:
  static constexpr double runaway = 1e6;  // diameters, in any coordinate

  FixTsgUpdate(LAMMPS_NS::LAMMPS* lmp, int narg, char** arg);
  int setmask() override;
  void final_integrate() override;

  void set_fixed(const std::vector<std::uint8_t>& fixed);  // per node
  void set_external(const ExternalForces& external);
  // Before a run of cycles first_cycle, first_cycle + 1, ...: clears the reactions.
  void start(const CycleConstants<double>& constants, std::uint64_t first_cycle);
  // After it: the reactions summed over the ranks (in increasing node index), and the first
  // node left non-finite (RunStatus::no_node if none).
  std::vector<Vec3d> reactions() const;
  std::uint32_t bad_node() const { return bad_node_; }

 private:
  Vec3d traps(std::uint32_t node, Vec3d x) const;

  static constexpr std::uint32_t not_fixed = RunStatus::no_node;
  std::vector<std::uint32_t> fixed_slot_;  // per node: its index among the fixed nodes
  std::vector<Vec3d> reactions_;           // this rank's share, per fixed node
  ExternalForces external_;
  std::vector<std::uint32_t> trap_order_;  // trap indices by node (stable)
  CycleConstants<double> constants_;
  std::uint64_t first_cycle_ = 0;
  LAMMPS_NS::bigint first_step_ = 0;
  std::uint32_t bad_node_ = RunStatus::no_node;
};

}  // namespace tsg::lammps
