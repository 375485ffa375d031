#include "backends/lammps/collective.h"

#include <algorithm>
#include <type_traits>

namespace tsg::lammps {
namespace {

template <class T>
void share_bytes(T& value, MPI_Comm comm) {
  static_assert(std::is_trivially_copyable_v<T>);
  MPI_Bcast(&value, int(sizeof(T)), MPI_BYTE, 0, comm);
}

// A vector of plain values, in pieces of at most 1 GiB (MPI counts are ints).
template <class T>
void share_bytes(std::vector<T>& values, MPI_Comm comm) {
  static_assert(std::is_trivially_copyable_v<T>);
  std::uint64_t size = values.size();
  share_bytes(size, comm);
  values.resize(size);
  auto* bytes = reinterpret_cast<char*>(values.data());
  const std::uint64_t total = size * sizeof(T), piece = std::uint64_t(1) << 30;
  for (std::uint64_t at = 0; at < total; at += piece)
    MPI_Bcast(bytes + at, int(std::min(piece, total - at)), MPI_BYTE, 0, comm);
}

}  // namespace

void share(Header& h, MPI_Comm comm) { share_bytes(h, comm); }

void share(LoadData& d, MPI_Comm comm) {
  std::vector<char> path(d.data_file.begin(), d.data_file.end());
  share_bytes(path, comm);
  d.data_file.assign(path.begin(), path.end());
  share_bytes(d.classes, comm);
  share_bytes(d.spring_classes, comm);
  share_bytes(d.fixed_nodes, comm);
  share_bytes(d.ghost_cutoff, comm);
  share_bytes(d.list_bin, comm);
  share_bytes(d.sort_bin, comm);
  share_bytes(d.nodes, comm);
}

void share(StepData& d, MPI_Comm comm) {
  share_bytes(d.springs, comm);
  share_bytes(d.drag_length, comm);
}

void share(SpringTypesUpdate& u, MPI_Comm comm) {
  share_bytes(u.classes, comm);
  share_bytes(u.retypes, comm);
  share_bytes(u.step_springs, comm);
}

void share(RunRequest& r, MPI_Comm comm) { share_bytes(r, comm); }

void share(ExternalForces& e, MPI_Comm comm) {
  share_bytes(e.force, comm);
  share_bytes(e.traps, comm);
}

void share(std::vector<KinematicMove>& moves, MPI_Comm comm) { share_bytes(moves, comm); }

}  // namespace tsg::lammps
