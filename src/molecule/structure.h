// Molecules from the Protein Data Bank: PDB or mmCIF files, plain or gzipped, read with gemmi
// into a flat list of atoms (docs/molecules.md).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "core/parameters.h"
#include "core/vec3.h"

namespace tsg {

struct Atom {
  std::string chain, residue, name, element;
  int sequence = 0;     // residue number
  bool hetero = false;  // HETATM: ligands, ions, waters
  Vec3d position;       // Angstrom
  double b_factor = 0;  // Angstrom^2
  double occupancy = 1;
};

struct ReadOptions {
  bool hydrogens = false;  // keep hydrogen (and deuterium) atoms
  bool waters = false;     // keep water molecules
};
template <>
const ParameterTable<ReadOptions>& parameters<ReadOptions>();

struct Molecule {
  std::string file;
  std::vector<Atom> atoms;  // the first model; of alternative conformations, the first
  std::size_t models = 0;
  std::size_t dropped_altloc = 0, dropped_hydrogens = 0, dropped_waters = 0;
  std::size_t dropped_duplicates = 0;  // exact duplicates: same residue, same name, no altloc
};

// Coordinates beyond this (Angstrom; 100 um) are refused as corrupt.
inline constexpr double max_coordinate_angstrom = 1e6;

// Throws ParameterError naming the file (and gemmi's reason, with its line where it gives one)
// for a file that is missing, empty, not a coordinate file or malformed, and naming the atom for
// coordinates, B-factor or occupancy that are not finite (or coordinates beyond the bound).
Molecule read_molecule(const std::string& file, const ReadOptions& options = {});

struct MoleculeSummary {
  std::vector<std::string> chains;
  std::size_t residues = 0, atoms = 0;
  double b_min = 0, b_max = 0;
  std::vector<std::string> hetero_groups;  // residue names of HETATM groups (no water)
};
MoleculeSummary summarise(const Molecule& m);

// Van der Waals radius in Angstrom (Bondi 1964; 1.8 for elements not in the table).
double van_der_waals_radius(const std::string& element);

}  // namespace tsg
