// What the field's tools need beside the positions to show a simulation as a molecule: an
// element, atom name, residue and chain for every node, lengths in Angstrom, time in ps, a box,
// the springs as bonds (docs/outputs.md). Built from a scene by scene/scene_topology.h; written
// as a PSF (bonds, masses; VMD, MDAnalysis), a PDB with CONECT records and a LAMMPS data file
// (the first frame; OVITO).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/system.h"

namespace tsg {

// Particles that are not atoms take element C, anchors the dummy element X (ASE's atomic number
// 0); a molecule's atoms keep their own.
inline constexpr const char* particle_element = "C";
inline constexpr const char* anchor_element = "X";

struct AtomName {
  std::string element, name, residue, chain;
  bool operator==(const AtomName&) const = default;
};

struct Topology {
  std::vector<AtomName> names;               // the distinct ones
  std::vector<std::uint32_t> name_of;        // per node, into names
  std::vector<std::int32_t> residue_number;  // per node
  double angstrom_per_unit = 1;              // one simulation length in Angstrom
  double mass_amu = 1;                       // a node's mass (every node has the unit mass)
  double ps_per_cycle = 1;                   // one cycle in ps (1 where there is no time scale)
  bool physical_time = false;                // false: times are cycles, written as if ps
  Vec3d box_origin{}, box_size{};            // Angstrom: the nodes at cycle 0, with a margin

  std::size_t size() const { return name_of.size(); }
  const AtomName& name(std::size_t node) const { return names[name_of[node]]; }
};

// PSF (NAMD's space-separated flavour, read by VMD and MDAnalysis): atoms with segment (the
// object), residue, name, element as type, mass; the springs as bonds.
void write_psf(const std::string& path, const System& system, const Topology& topology);

// PDB of `positions` with CONECT records for the springs. A PDB's columns hold at most 99,999
// atoms and coordinates of -999.999 ... 9999.999 Angstrom: returns false (and writes nothing)
// when the scene does not fit, so the caller can say so.
bool write_pdb(const std::string& path, const System& system, const Topology& topology,
               const std::vector<Vec3d>& positions);

// LAMMPS data file (atom_style full, units real: Angstrom; OVITO, LAMMPS, MDAnalysis) of
// `positions`: an atom type per element, the object as molecule id, a bond per spring, the box.
// Any size (where a PDB has its limits).
void write_lammps_data(const std::string& path, const System& system, const Topology& topology,
                       const std::vector<Vec3d>& positions);

}  // namespace tsg
