// One LAMMPS on one communicator with the styles of backends/lammps/ (our fixes, bond and pair
// styles registered in its style maps, as its own factory does: Debian's LAMMPS loads no
// plugins). Every rank of the communicator makes the same calls in the same order; rank 0 alone
// has the system, whose atoms it hands out (atoms.h). The lammps backend (lammps_backend.cpp)
// drives it.
#pragma once

#include <mpi.h>

#include <string>
#include <vector>

#include "backends/lammps/collective.h"

namespace LAMMPS_NS {
class LAMMPS;
}

namespace tsg::lammps {

struct AtomSource;
class BondTsgSpring;
class FixTsgUpdate;
struct StepSource;

// A number in a LAMMPS command (%.17g: read back exactly).
std::string number17(double v);

struct RunResult {
  RunStatus status;
  std::vector<Vec3d> reactions;  // per fixed node, summed over the ranks
};

class Instance {
 public:
  Instance(MPI_Comm comm, double skin);
  ~Instance();
  Instance(const Instance&) = delete;
  Instance& operator=(const Instance&) = delete;

  // `source`: rank 0's nodes and springs (null elsewhere).
  void load(const LoadData& d, const AtomSource* source = nullptr);
  void load_step(const StepData& d);  // before the first overdamped run
  void set_external(const OutsideForces& outside);
  void move_fixed(const std::vector<KinematicMove>& moves);
  // New constants of the bond types and the springs that change type.
  void update_springs(const SpringTypesUpdate& u);
  // `source`: rank 0's whole springs and drag, for the overdamped step (null elsewhere).
  RunResult run(const RunRequest& r, const StepSource* source = nullptr);
  // Positions and velocities by node, on rank 0 (elsewhere empty) or on every rank.
  NodeState state(bool everywhere) const;
  // This rank's time in LAMMPS's timer categories over the runs since load (contacts, springs,
  // neighbour lists, communication, our fixes); the communication's bytes per step are its
  // ghost atoms' positions (24 bytes each) at the last run's end (`newton off`: nothing else
  // travels in a step without a rebuild).
  std::vector<StepTime> step_times() const { return times_; }

 private:
  void command(const std::string& c);
  void retype(const std::vector<Retype>& retypes);

  MPI_Comm comm_;
  double skin_;
  LAMMPS_NS::LAMMPS* lmp_ = nullptr;
  PairTsgContact* pair_ = nullptr;
  BondTsgSpring* bond_ = nullptr;
  FixTsgUpdate* update_fix_ = nullptr;
  std::uint64_t nodes_ = 0;
  bool exclude_bonded_ = true;
  bool ran_ = false;             // since load
  bool cutoff_changed_ = false;  // since the last run
  std::vector<StepTime> times_;
};

}  // namespace tsg::lammps
