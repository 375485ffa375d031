// What every rank of a lammps backend's communicator must be told, and how: the payloads of the
// backend's calls, each shared from rank 0 by MPI_Bcast (`share`, called by every rank: rank 0's
// value is sent, the others' overwritten). Under `mpirun tsg ...` only rank 0 runs the job; the
// other ranks wait in `serve_ranks` for a Header naming the call, then take its payload.
#pragma once

#include <mpi.h>

#include <cstdint>
#include <string>
#include <vector>

#include "backends/lammps/pair_tsg_contact.h"
#include "backends/lammps/spring_types.h"
#include "core/backend.h"
#include "core/cycle_constants.h"

namespace tsg::lammps {

enum class Call : std::int32_t {
  make,
  load,
  load_step,
  set_external,
  move_fixed,
  update_springs,
  run,
  state,
  destroy,
  quit
};

struct Header {
  Call call = Call::quit;
  std::int32_t instance = 0;  // which backend of rank 0
  double skin = 0;            // Call::make
};

// What every rank needs to load a system beside the atoms that rank 0 hands it (atoms.h): no
// more than tables of its kinds of atom and spring and its fixed nodes' ids.
struct LoadData {
  std::vector<AtomClass> classes;           // atom type - 1
  std::vector<SpringClass> spring_classes;  // bond type - 1 (spring_types.h)
  std::vector<std::uint32_t> fixed_nodes;   // increasing: a fixed node's reaction slot
  double ghost_cutoff = 0;
  double neighbour_bin = 0;  // the neighbour lists' bins (lammps_backend.cpp: bins)
  double sort_bin = 0;       // the bins LAMMPS sorts the atoms by every 1000 steps
  Vec3d lo, hi;              // the box: the nodes' and the ghost cut-off around them
  std::uint64_t nodes = 0, springs = 0;
};

// A piece of the atoms that rank 0 hands a rank at load (atoms.cpp): per atom its id, type,
// molecule id, position and velocity (3 values each) and bond count; then its bonds, atom by
// atom, each its type and the other end's atom id.
struct AtomBond {
  std::int32_t type = 0, partner = 0;
};
struct AtomPiece {
  std::vector<std::int32_t> id, type, molecule, bonds;
  std::vector<double> x, v;
  std::vector<AtomBond> bond;
};

// What the overdamped step needs beyond that, sent before its first run: how many spring
// networks there are (overdamped.h: spring_networks, found by rank 0). Each atom carries its
// own as its molecule id (atoms.h), by which its rank knows where to send it.
struct StepData {
  std::uint64_t networks = 0;
};

// A rank's share of the overdamped step's springs and nodes, dealt out by rank 0 at every
// assignment of the networks to the ranks (fix tsg/update): the springs of the networks it
// solves and of the reactions it sums (in spring order), and those networks' free nodes with
// their drag lengths (in node order).
struct StepSpring {
  std::uint32_t id = 0, a = 0, b = 0;
  std::int32_t type = 0;  // bond type (1-based)
};
struct StepShare {
  std::vector<StepSpring> springs;
  std::vector<std::uint32_t> nodes;
  std::vector<double> drag_length;  // per node of `nodes`
};

// The forces from outside as every rank keeps them: a constant force for each node that has
// one (increasing node), not one for every node (24 bytes a node on every rank, as it was
// until 2026-12-25), and the traps.
struct NodeForce {
  std::uint32_t node = 0;
  Vec3d force;
};
struct OutsideForces {
  std::vector<NodeForce> forces;
  std::vector<Trap> traps;  // applied in this order
};
OutsideForces outside_forces(const ExternalForces& e);

struct RunRequest {
  CycleConstants<double> constants;
  std::uint8_t overdamped = 0;  // the overdamped dynamics, with these constants:
  OverdampedConstants step;
  double collision_strength = 0, contact_force_cap = 0;
  std::uint8_t exclude_bonded_contacts = 1;
  std::uint64_t first_cycle = 0, cycles = 0;
};

void share(Header& h, MPI_Comm comm);
void share(LoadData& d, MPI_Comm comm);
void share(StepData& d, MPI_Comm comm);
// Every rank's share from rank 0's `shares` (one per rank, there; empty elsewhere): each rank
// gets its own.
StepShare deal(std::vector<StepShare>& shares, MPI_Comm comm);
void send(const AtomPiece& p, int to, MPI_Comm comm);
void receive(AtomPiece& p, int from, MPI_Comm comm);
void share(SpringTypesUpdate& u, MPI_Comm comm);
void share(RunRequest& r, MPI_Comm comm);
void share(OutsideForces& e, MPI_Comm comm);
void share(std::vector<KinematicMove>& moves, MPI_Comm comm);

}  // namespace tsg::lammps
