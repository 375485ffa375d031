// The box, the atoms and the bonds of an instance, made by rank 0 handing each rank the nodes
// its subdomain holds, with their springs, in pieces (collective: every rank of the
// communicator calls create_atoms). LAMMPS's data file reader, which this replaces, had every
// rank parse the whole system's text, and a temporary file of it (about 300 bytes a node).
#pragma once

#include <vector>

#include "backends/lammps/collective.h"
#include "backends/lammps/spring_types.h"
#include "core/system.h"

namespace LAMMPS_NS {
class LAMMPS;
}

namespace tsg::lammps {

// Rank 0's nodes as atoms: atom id = node + 1, atom type (1-based) per node, molecule id its
// spring network + 1 (overdamped.h: spring_networks; 0 for a fixed node), which travels with
// the atom from rank to rank (the overdamped step sends an atom to its network's rank); its
// springs as bonds (bond type per spring, `newton off`: held by both ends).
struct AtomSource {
  const Nodes& nodes;
  const std::vector<int>& atom_type;
  const std::vector<std::uint32_t>& network;
  const SpringTypes& springs;
};

// After the styles and before the coefficients: the box of `d` (its atom and bond types, and
// bonds per atom for the node with most springs), then the atoms. `source`: rank 0's (read there
// only). Throws std::runtime_error where LAMMPS made fewer atoms than there are nodes.
void create_atoms(LAMMPS_NS::LAMMPS* lmp, MPI_Comm comm, const LoadData& d,
                  const AtomSource* source);

}  // namespace tsg::lammps
