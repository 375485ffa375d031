// MPI for the lammps backend: started once per process (alone when not under mpirun), finished
// at exit; whether this process is rank 0 driving the others (lammps_join_ranks).
#pragma once

namespace tsg::lammps {

void start_mpi();
bool drives_other_ranks();

}  // namespace tsg::lammps
