// The backends present in this build, by name.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "backends/cpu.h"
#include "core/backend.h"

namespace tsg {

struct BackendOptions {
  int threads = 0;           // cpu: OpenMP threads, 0 = all cores
  double skin = tuned_skin;  // cpu, cuda: neighbour-list skin, diameters, or 0: tuned (speed,
                             // not results)
};

// Names of the backends built into this program, the reference first.
std::vector<std::string> backend_names();

// Why a backend of this build cannot run on this machine (the cuda backend without a usable
// GPU); empty when it can.
std::string backend_unavailable(std::string_view name);

// Under an MPI launcher (`mpirun -np N tsg ...`, docs/mpi.md) in a build with the lammps
// backend: rank 0 gets nullopt and runs the job (printing and writing its outputs alone), its
// lammps backends spanning every rank; each other rank serves them until rank 0 ends and gets
// the status to exit with. Alone, or without the lammps backend: nullopt.
std::optional<int> join_ranks();

// Throws ParameterError naming the unknown backend and the ones available.
std::unique_ptr<Backend> make_backend(std::string_view name, const BackendOptions& options = {});

}  // namespace tsg
