// Fix tsg/update: the thesis's update (docs/model.md, Eq. 4-5) of every atom once LAMMPS has
// summed the contacts and springs into f (final_integrate): core/physics.h's step_node with the
// forces from outside (traps, gravity, constant forces, Brownian kicks from Philox keyed by the
// global node id and the cycle, so that the result does not depend on the ranks), the fixed
// nodes' kinematic move and their reactions. Or the overdamped dynamics' step: LAMMPS sums the
// contacts only (the springs' styles are off); each spring network (component) is solved by
// one rank (backends/overdamped.h, as the host backends solve it), the rank that held most of
// its atoms when it was last assigned (start()), which then gets that network's springs and
// drag from rank 0 (the rank holds only its networks' springs); each cycle every rank sends its
// free atoms' positions and explicit forces to the ranks that solve their networks, its fixed
// atoms' positions to every rank, and gets back its atoms' displacements (docs/mpi.md). After a
// cycle that leaves a node non-finite, or farther than `runaway` from the origin (LAMMPS bins
// space: a domain of ~1e9 diameters it cannot bin, and one node far out makes it allocate bins all
// the way), it stops the run (LAMMPS's timeout, as fix halt does).
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "backends/lammps/collective.h"
#include "backends/lammps/pair_tsg_contact.h"
#include "backends/lammps/spring_types.h"
#include "backends/overdamped.h"
#include "core/backend.h"
#include "core/cycle_constants.h"
#include "fix.h"

namespace tsg::lammps {

// What rank 0 keeps of the whole system for the overdamped step (the backend's): each rank's
// share of it goes out at every assignment of the networks.
struct StepSource {
  const SpringTypes& springs;
  const std::vector<std::uint32_t>& network;  // per node
  const std::vector<double>& drag_length;     // per node
};

// The counts and offsets of an all-to-all exchange (fix_tsg_update.cpp: all_to_all).
struct AllToAll {
  std::vector<int> send_counts, send_offsets, receive_counts, receive_offsets;
};

class FixTsgUpdate final : public LAMMPS_NS::Fix {
 public:
  static constexpr double runaway = 1e6;  // diameters, in any coordinate
  // The per-atom integer (fix property/atom i_tsg_held) that mark_held() fills.
  static constexpr const char* held_property = "tsg_held";

  FixTsgUpdate(LAMMPS_NS::LAMMPS* lmp, int narg, char** arg);
  int setmask() override;
  void final_integrate() override;

  // The atom types (which are fixed) and the fixed nodes' ids, increasing.
  void set_fixed(const std::vector<AtomClass>& types, const std::vector<std::uint32_t>& fixed);
  void set_external(const OutsideForces& outside);
  // The bond types' constants (at load and after a live change), and the springs that change
  // type.
  void set_spring_classes(const std::vector<SpringClass>& classes) { classes_ = classes; }
  void retype(const std::vector<Retype>& retypes);
  // Each node's spring network, before the first overdamped run (set_fixed first).
  void load_step(const StepData& d);
  // Before a run of cycles first_cycle, first_cycle + 1, ...: clears the reactions. `step`:
  // the overdamped dynamics' constants, null for the thesis's update; `source`: rank 0's.
  void start(const CycleConstants<double>& constants, std::uint64_t first_cycle,
             const OverdampedConstants* step = nullptr, const StepSource* source = nullptr);
  // After it: the reactions summed over the ranks (in increasing node index), and the first
  // node left non-finite (RunStatus::no_node if none).
  std::vector<Vec3d> reactions() const;
  std::uint32_t bad_node() const { return bad_node_; }

 private:
  Vec3d traps(std::uint32_t node, Vec3d x) const;
  Vec3d constant_force(std::uint32_t node) const;  // zero for a node without one
  // Each network to the rank that holds most of its atoms (every rank computes the same, at
  // overdamped runs as start() says), and each rank's share of rank 0's source to it: the step
  // of its networks, made afresh.
  void assign_networks(const StepSource* source);
  std::vector<StepShare> shares(const StepSource& source) const;  // on rank 0
  void hold(StepShare share);
  // Each free atom's index among its network's rank's held nodes, in the per-atom integer
  // `held_property` (LAMMPS's fix property/atom, made by the instance: it travels with the
  // atom), after each assignment: each cycle sends an atom with it, so that the solving rank
  // places it without a search.
  void mark_held();
  // A held spring as the step numbers it (its ends among the held nodes), its constants its
  // type's; and all of them.
  Spring held_spring(const StepSpring& sp) const;
  std::vector<Spring> held_springs() const;
  // A node's index among the held nodes (one that is not held: not_fixed).
  std::uint32_t held(std::uint32_t node) const;
  // A local atom's spring network (its molecule id - 1; no_component for a fixed atom).
  std::uint32_t network_of(int atom) const;
  // One overdamped step of this rank's atoms; returns its first bad node.
  std::uint32_t overdamped_step(std::uint64_t cycle);

  static constexpr std::uint32_t not_fixed = RunStatus::no_node;
  // A fixed node's index among the fixed nodes (not_fixed for a free one).
  std::uint32_t slot(std::uint32_t node) const;
  std::vector<std::uint8_t> fixed_type_;    // per atom type - 1
  std::vector<std::uint32_t> fixed_nodes_;  // increasing
  std::vector<Vec3d> reactions_;            // this rank's share, per fixed node
  OutsideForces outside_;
  std::vector<std::uint32_t> trap_order_;  // trap indices by node (stable)
  CycleConstants<double> constants_;
  std::uint64_t first_cycle_ = 0;
  LAMMPS_NS::bigint first_step_ = 0;
  std::uint32_t bad_node_ = RunStatus::no_node;
  // The overdamped dynamics: its constants and each network's rank; and what this rank solves:
  // its networks' nodes and the fixed nodes their springs reach (by id, increasing), those
  // springs (and the ones whose reactions it sums) by id, in the step's numbering, and per held
  // node the position, force and displacement. No array over the whole system's nodes: a rank
  // keeps what it holds and solves.
  bool overdamped_ = false;
  OverdampedConstants step_constants_;
  std::vector<SpringClass> classes_;  // per bond type - 1
  std::uint64_t networks_ = 0;
  std::vector<int> owner_;
  // At a 0.1 ms step, a thousand cycles let a 2.4 um microtubule in 0.1 Pa s diffuse about 70
  // nm (3 diameters): little beside a rank's subdomain, and reassigning scans every node.
  static constexpr std::uint64_t reassign_every = 1000;
  std::uint64_t assigned_at_ = 0;         // the first cycle of the run that last assigned them
  std::vector<std::uint32_t> nodes_;      // increasing: held() searches it
  int held_slot_ = -1;                    // of held_property among LAMMPS's per-atom integers
  std::vector<StepSpring> held_springs_;  // 16 bytes each: the step keeps its own copy
  std::unique_ptr<OverdampedStep> step_;
  struct Reaction {
    std::uint32_t held;  // of held_springs_
    Spring spring;       // held_spring
  };
  std::vector<Reaction> reaction_springs_;  // the held springs with a fixed end
  std::vector<Vec3d> x_, f_, dx_;
  // A cycle's exchange (overdamped_step), kept from cycle to cycle so that a cycle allocates
  // nothing once the sizes have settled.
  struct Exchange {
    std::vector<double> fixed_mine, fixed_all, send, received, back, displacement;
    std::vector<std::uint32_t> local;  // each received atom's index among the held nodes
    std::vector<std::vector<double>> out;
    std::vector<std::vector<int>> sent;
    std::vector<int> counts, offsets;
    AllToAll plan;
  } exchange_;
};

}  // namespace tsg::lammps
