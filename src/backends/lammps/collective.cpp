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

// A vector of plain values from one rank to another, in pieces of at most 1 GiB.
template <class T>
void send_bytes(const std::vector<T>& values, int to, MPI_Comm comm) {
  static_assert(std::is_trivially_copyable_v<T>);
  const std::uint64_t size = values.size();
  MPI_Send(&size, 1, MPI_UINT64_T, to, 0, comm);
  const auto* bytes = reinterpret_cast<const char*>(values.data());
  const std::uint64_t total = size * sizeof(T), piece = std::uint64_t(1) << 30;
  for (std::uint64_t at = 0; at < total; at += piece)
    MPI_Send(bytes + at, int(std::min(piece, total - at)), MPI_BYTE, to, 0, comm);
}

template <class T>
void receive_bytes(std::vector<T>& values, int from, MPI_Comm comm) {
  std::uint64_t size = 0;
  MPI_Recv(&size, 1, MPI_UINT64_T, from, 0, comm, MPI_STATUS_IGNORE);
  values.resize(size);
  auto* bytes = reinterpret_cast<char*>(values.data());
  const std::uint64_t total = size * sizeof(T), piece = std::uint64_t(1) << 30;
  for (std::uint64_t at = 0; at < total; at += piece)
    MPI_Recv(bytes + at, int(std::min(piece, total - at)), MPI_BYTE, from, 0, comm,
             MPI_STATUS_IGNORE);
}

}  // namespace

void share(Header& h, MPI_Comm comm) { share_bytes(h, comm); }

void share(LoadData& d, MPI_Comm comm) {
  share_bytes(d.classes, comm);
  share_bytes(d.spring_classes, comm);
  share_bytes(d.fixed_nodes, comm);
  share_bytes(d.ghost_cutoff, comm);
  share_bytes(d.neighbour_bin, comm);
  share_bytes(d.sort_bin, comm);
  share_bytes(d.lo, comm);
  share_bytes(d.hi, comm);
  share_bytes(d.nodes, comm);
  share_bytes(d.springs, comm);
}

void share(StepData& d, MPI_Comm comm) { share_bytes(d.networks, comm); }

StepShare deal(std::vector<StepShare>& shares, MPI_Comm comm) {
  int rank = 0, ranks = 1;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &ranks);
  StepShare mine;
  if (rank == 0) {
    for (int r = 1; r < ranks; ++r) {
      send_bytes(shares[std::size_t(r)].springs, r, comm);
      send_bytes(shares[std::size_t(r)].nodes, r, comm);
      send_bytes(shares[std::size_t(r)].drag_length, r, comm);
      shares[std::size_t(r)] = {};
    }
    mine = std::move(shares[0]);
  } else {
    receive_bytes(mine.springs, 0, comm);
    receive_bytes(mine.nodes, 0, comm);
    receive_bytes(mine.drag_length, 0, comm);
  }
  return mine;
}

void send(const AtomPiece& p, int to, MPI_Comm comm) {
  for (const auto* v : {&p.id, &p.type, &p.molecule, &p.bonds}) send_bytes(*v, to, comm);
  send_bytes(p.x, to, comm);
  send_bytes(p.v, to, comm);
  send_bytes(p.bond, to, comm);
}

void receive(AtomPiece& p, int from, MPI_Comm comm) {
  for (auto* v : {&p.id, &p.type, &p.molecule, &p.bonds}) receive_bytes(*v, from, comm);
  receive_bytes(p.x, from, comm);
  receive_bytes(p.v, from, comm);
  receive_bytes(p.bond, from, comm);
}

void share(SpringTypesUpdate& u, MPI_Comm comm) {
  share_bytes(u.classes, comm);
  share_bytes(u.retypes, comm);
  share_bytes(u.ghost_cutoff, comm);
}

void share(RunRequest& r, MPI_Comm comm) { share_bytes(r, comm); }

OutsideForces outside_forces(const ExternalForces& e) {
  OutsideForces out;
  for (std::size_t i = 0; i < e.force.size(); ++i)
    if (!(e.force[i] == Vec3d{})) out.forces.push_back({std::uint32_t(i), e.force[i]});
  out.traps = e.traps;
  return out;
}

void share(OutsideForces& e, MPI_Comm comm) {
  share_bytes(e.forces, comm);
  share_bytes(e.traps, comm);
}

void share(std::vector<KinematicMove>& moves, MPI_Comm comm) { share_bytes(moves, comm); }

}  // namespace tsg::lammps
