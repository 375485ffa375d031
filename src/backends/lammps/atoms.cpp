#include "backends/lammps/atoms.h"

#include <mpi.h>

#include <algorithm>
#include <span>
#include <stdexcept>
#include <string>

#include "atom.h"
#include "backends/lammps/instance.h"
#include "backends/overdamped.h"
#include "comm.h"
#include "domain.h"
#include "lammps.h"
#include "library.h"

namespace tsg::lammps {
namespace {

using LAMMPS_NS::LAMMPS;
static_assert(sizeof(LAMMPS_NS::tagint) == sizeof(std::int32_t), "LAMMPS's small ids");

constexpr std::size_t piece_atoms = std::size_t(1) << 16;  // about 4 MB a piece

void command(LAMMPS* lmp, const std::string& c) { lammps_command(lmp, c.c_str()); }

// Each node's springs, in spring order: both ends of a bond list it in the order the retypes
// count bonds in (instance.cpp), as LAMMPS's data file reader did.
struct NodeSprings {
  std::vector<std::uint32_t> offset;  // node count + 1 (2 entries a spring: below 2^32)
  std::vector<std::uint32_t> spring;

  std::uint32_t degree(std::size_t n) const { return offset[n + 1] - offset[n]; }
};

NodeSprings node_springs(const SpringTypes& t, std::size_t nodes) {
  NodeSprings c;
  c.offset.assign(nodes + 1, 0);
  for (std::size_t s = 0; s < t.size(); ++s) {
    const auto [a, b] = t.ends(s);
    ++c.offset[a + 1];
    ++c.offset[b + 1];
  }
  for (std::size_t n = 0; n < nodes; ++n) c.offset[n + 1] += c.offset[n];
  c.spring.resize(c.offset[nodes]);
  std::vector<std::uint32_t> fill(c.offset.begin(), c.offset.end() - 1);
  for (std::size_t s = 0; s < t.size(); ++s) {
    const auto [a, b] = t.ends(s);
    c.spring[fill[a]++] = std::uint32_t(s);
    c.spring[fill[b]++] = std::uint32_t(s);
  }
  return c;
}

// The nodes of each rank's subdomain, on rank 0 (collective: every rank gives its subdomain):
// node ids grouped by rank, from offset[r] to offset[r + 1]. A rank holds x where lo <= x < hi
// in each dimension (Domain::ownatom, which LAMMPS's create_atoms asks): Comm::coord2proc's
// answer where that holds, else the rank whose subdomain it is.
struct RankNodes {
  std::vector<std::uint32_t> node;
  std::vector<std::size_t> offset;
};

RankNodes rank_nodes(LAMMPS* lmp, MPI_Comm comm, const Nodes* nodes) {
  int rank = 0, ranks = 1;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &ranks);
  const LAMMPS_NS::Domain& domain = *lmp->domain;
  const double mine[6] = {domain.sublo[0], domain.sublo[1], domain.sublo[2],
                          domain.subhi[0], domain.subhi[1], domain.subhi[2]};
  std::vector<double> box(rank == 0 ? 6 * std::size_t(ranks) : 0);
  MPI_Gather(mine, 6, MPI_DOUBLE, box.data(), 6, MPI_DOUBLE, 0, comm);
  RankNodes out;
  if (!nodes) return out;
  const auto holds = [&](int r, double* x) {
    const double* b = &box[6 * std::size_t(r)];
    return x[0] >= b[0] && x[0] < b[3] && x[1] >= b[1] && x[1] < b[4] && x[2] >= b[2] &&
           x[2] < b[5];
  };
  std::vector<std::int32_t> owner(nodes->size());
  out.offset.assign(std::size_t(ranks) + 1, 0);
  for (std::size_t i = 0; i < owner.size(); ++i) {
    double x[3] = {nodes->position[i].x, nodes->position[i].y, nodes->position[i].z};
    int grid[3];
    int r = lmp->comm->coord2proc(x, grid[0], grid[1], grid[2]);
    for (int k = 0; k < ranks && !holds(r, x); ++k)
      if (holds(k, x)) r = k;  // else LAMMPS makes no atom, which create_atoms reports
    owner[i] = r;
    ++out.offset[std::size_t(r) + 1];
  }
  for (std::size_t r = 0; r < std::size_t(ranks); ++r) out.offset[r + 1] += out.offset[r];
  out.node.resize(owner.size());
  std::vector<std::size_t> fill(out.offset.begin(), out.offset.end() - 1);
  for (std::size_t i = 0; i < owner.size(); ++i)
    out.node[fill[std::size_t(owner[i])]++] = std::uint32_t(i);
  return out;
}

AtomPiece piece(const AtomSource& s, const NodeSprings& c, std::span<const std::uint32_t> nodes) {
  AtomPiece p;
  for (const std::uint32_t n : nodes) {
    const Vec3d x = s.nodes.position[n], v = s.nodes.velocity[n];
    p.id.push_back(std::int32_t(n) + 1);
    p.type.push_back(s.atom_type[n]);
    p.molecule.push_back(s.network[n] == no_component ? 0 : std::int32_t(s.network[n]) + 1);
    p.x.insert(p.x.end(), {x.x, x.y, x.z});
    p.v.insert(p.v.end(), {v.x, v.y, v.z});
    p.bonds.push_back(std::int32_t(c.degree(n)));
    for (std::uint32_t e = c.offset[n]; e < c.offset[n + 1]; ++e) {
      const std::uint32_t sp = c.spring[e];
      const auto [a, b] = s.springs.ends(sp);
      p.bond.push_back({s.springs.type_of(sp), std::int32_t(a == n ? b : a) + 1});
    }
  }
  return p;
}

// A piece's atoms made on this rank (collective: LAMMPS counts its atoms over the ranks), and
// their molecule ids and bonds.
void add(LAMMPS* lmp, const AtomPiece& p) {
  LAMMPS_NS::Atom& atom = *lmp->atom;
  const int first = atom.nlocal;
  // Ids never null, even for no atoms: LAMMPS would number the atoms itself then (on this rank
  // alone, a collective call the others do not make).
  const std::int32_t none = 0;
  lammps_create_atoms(lmp, int(p.id.size()), p.id.empty() ? &none : p.id.data(), p.type.data(),
                      p.x.data(), p.v.data(), nullptr, 0);
  std::size_t e = 0;
  for (std::size_t k = 0; k < p.id.size(); e += std::size_t(p.bonds[k++])) {
    const int i = atom.map(p.id[k]);
    if (i < first) continue;  // made on no rank (reported after the last piece)
    atom.molecule[i] = p.molecule[k];
    atom.num_bond[i] = p.bonds[k];
    for (int m = 0; m < p.bonds[k]; ++m) {
      atom.bond_type[i][m] = p.bond[e + std::size_t(m)].type;
      atom.bond_atom[i][m] = p.bond[e + std::size_t(m)].partner;
    }
  }
}

}  // namespace

void create_atoms(LAMMPS* lmp, MPI_Comm comm, const LoadData& d, const AtomSource* source) {
  int rank = 0, ranks = 1;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &ranks);
  if (rank != 0) source = nullptr;  // every rank's backend may have the system (tests do)
  NodeSprings springs;
  std::uint32_t most = 0;  // springs of one node
  if (source) {
    springs = node_springs(source->springs, source->nodes.size());
    for (std::size_t n = 0; n < source->nodes.size(); ++n) most = std::max(most, springs.degree(n));
  }
  MPI_Bcast(&most, 1, MPI_UINT32_T, 0, comm);
  command(lmp, "region tsg_box block " + number17(d.lo.x) + " " + number17(d.hi.x) + " " +
                   number17(d.lo.y) + " " + number17(d.hi.y) + " " + number17(d.lo.z) + " " +
                   number17(d.hi.z) + " units box");
  const std::size_t atom_types = std::max<std::size_t>(d.classes.size(), 1);
  std::string box = "create_box " + std::to_string(atom_types) + " tsg_box";
  if (!d.spring_classes.empty())
    box += " bond/types " + std::to_string(d.spring_classes.size()) + " extra/bond/per/atom " +
           std::to_string(most);
  command(lmp, box);
  command(lmp, "mass * 1.0");

  const RankNodes share = rank_nodes(lmp, comm, source ? &source->nodes : nullptr);
  std::uint64_t pieces = 0;
  if (source)
    for (std::size_t r = 0; r < std::size_t(ranks); ++r)
      pieces = std::max<std::uint64_t>(
          pieces, (share.offset[r + 1] - share.offset[r] + piece_atoms - 1) / piece_atoms);
  MPI_Bcast(&pieces, 1, MPI_UINT64_T, 0, comm);
  for (std::uint64_t k = 0; k < pieces; ++k) {
    AtomPiece p;
    if (source) {
      const auto of_rank = [&](std::size_t r) {
        const std::size_t first = std::min(share.offset[r] + k * piece_atoms, share.offset[r + 1]);
        const std::size_t last = std::min(first + piece_atoms, share.offset[r + 1]);
        return std::span<const std::uint32_t>(share.node).subspan(first, last - first);
      };
      for (int r = 1; r < ranks; ++r)
        send(piece(*source, springs, of_rank(std::size_t(r))), r, comm);
      p = piece(*source, springs, of_rank(0));
    } else {
      receive(p, 0, comm);
    }
    add(lmp, p);
  }
  if (lmp->atom->natoms != LAMMPS_NS::bigint(d.nodes))
    throw std::runtime_error("lammps backend: LAMMPS made " + std::to_string(lmp->atom->natoms) +
                             " atoms of " + std::to_string(d.nodes) +
                             " nodes (a node in no rank's subdomain)");
  lmp->atom->nbonds = LAMMPS_NS::bigint(d.springs);
}

}  // namespace tsg::lammps
