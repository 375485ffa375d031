// The lammps backend: the same System run by LAMMPS (its library interface, one instance per
// backend on an MPI communicator), which decomposes space over MPI ranks and machines
// (docs/mpi.md). Particles and anchors are atom types, springs bonds (bond style tsg/spring,
// each end pulled with its own constant), contacts pair style tsg/contact, the update fix
// tsg/update (backends/lammps/). Built when CMake finds LAMMPS and MPI (TSG_HAVE_LAMMPS).
#pragma once

#include <memory>
#include <optional>

#include "core/backend.h"

namespace tsg {

// LAMMPS's neighbour list does not tune its skin: a skin of 0 (the cpu and cuda backends' tuned
// one, the default) is this one.
inline constexpr double lammps_skin = 0.8;

// On every rank of MPI_COMM_WORLD, in double precision. skin: the neighbour-list skin
// (diameters), or 0 for lammps_skin. After lammps_join_ranks on rank 0 it drives the other ranks'
// share (they serve it); otherwise every rank must make the same calls (a test run by mpirun).
std::unique_ptr<Backend> make_lammps_backend(double skin);
// The same on this process alone (MPI_COMM_SELF): for comparing rank counts in one job.
std::unique_ptr<Backend> make_lammps_backend_on_this_rank(double skin);

// Under an MPI launcher (mpirun sets a rank in the environment): joins the job's ranks. Rank 0
// returns nullopt and runs the job, its lammps backends driving the other ranks; every other
// rank serves them until rank 0 ends and returns its exit status. Not launched by MPI: nullopt
// (MPI then starts alone when a lammps backend is first made).
std::optional<int> lammps_join_ranks();
// The number of ranks in MPI_COMM_WORLD (starts MPI).
int lammps_rank_count();

}  // namespace tsg
