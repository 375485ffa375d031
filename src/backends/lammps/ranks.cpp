#include "backends/lammps/ranks.h"

#include <mpi.h>

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <map>
#include <memory>

#include "backends/lammps.h"
#include "backends/lammps/collective.h"
#include "backends/lammps/instance.h"

namespace tsg {
namespace lammps {
namespace {

bool driving = false;

void finish_mpi() {
  int finished = 0;
  MPI_Finalized(&finished);
  if (!finished) MPI_Finalize();
}

void release_other_ranks() {
  Header h;
  h.call = Call::quit;
  share(h, MPI_COMM_WORLD);
}

bool launched_by_mpi() {
  return std::getenv("OMPI_COMM_WORLD_SIZE") || std::getenv("PMI_SIZE") || std::getenv("PMIX_RANK");
}

// A rank other than 0: every call of rank 0's lammps backends, on this rank's share of them.
int serve() {
  std::map<std::int32_t, std::unique_ptr<Instance>> instances;
  for (;;) {
    Header h;
    share(h, MPI_COMM_WORLD);
    switch (h.call) {
      case Call::make:
        instances[h.instance] = std::make_unique<Instance>(MPI_COMM_WORLD, h.skin);
        break;
      case Call::load: {
        LoadData d;
        share(d, MPI_COMM_WORLD);
        instances.at(h.instance)->load(d);
        break;
      }
      case Call::load_step: {
        StepData d;
        share(d, MPI_COMM_WORLD);
        instances.at(h.instance)->load_step(d);
        break;
      }
      case Call::set_external: {
        OutsideForces e;
        share(e, MPI_COMM_WORLD);
        instances.at(h.instance)->set_external(e);
        break;
      }
      case Call::move_fixed: {
        std::vector<KinematicMove> moves;
        share(moves, MPI_COMM_WORLD);
        instances.at(h.instance)->move_fixed(moves);
        break;
      }
      case Call::update_springs: {
        SpringTypesUpdate u;
        share(u, MPI_COMM_WORLD);
        instances.at(h.instance)->update_springs(u);
        break;
      }
      case Call::run: {
        RunRequest r;
        share(r, MPI_COMM_WORLD);
        instances.at(h.instance)->run(r);
        break;
      }
      case Call::state: instances.at(h.instance)->state(false); break;
      case Call::destroy: instances.erase(h.instance); break;
      case Call::quit: return 0;
    }
  }
}

}  // namespace

void start_mpi() {
  int started = 0;
  MPI_Initialized(&started);
  if (started) return;
  MPI_Init(nullptr, nullptr);
  std::atexit(finish_mpi);
}

bool drives_other_ranks() { return driving; }

}  // namespace lammps

std::optional<int> lammps_join_ranks() {
  if (!lammps::launched_by_mpi()) return std::nullopt;
  lammps::start_mpi();
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  if (rank == 0) {
    lammps::driving = size > 1;
    if (lammps::driving) std::atexit(lammps::release_other_ranks);  // runs before finish_mpi
    return std::nullopt;
  }
  try {
    return lammps::serve();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tsg: error on MPI rank %d: %s\n", rank, e.what());
    MPI_Abort(MPI_COMM_WORLD, 2);
    return 2;
  }
}

int lammps_rank_count() {
  lammps::start_mpi();
  int size = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  return size;
}

}  // namespace tsg
