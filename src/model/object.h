// What an object builder added to a System: its nodes and its range of springs. Measurements,
// scenes and joints find an object's parts through it.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "io/topology.h"

namespace tsg {

struct ObjectNodes {
  std::uint32_t id = 0;                                   // the object id written on its nodes
  std::vector<std::uint32_t> particles;                   // in chain order
  std::vector<std::array<std::uint32_t, 4>> anchor_sets;  // tensegrity only, along the axis
  std::size_t first_spring = 0, spring_count = 0;         // springs [first, first + count)
  std::vector<double> b_factor;  // molecules: per particle (atom or grain mean), Angstrom^2
  // Molecules: per particle, the atom it is (or a grain's name) and its residue number.
  std::vector<AtomName> atom_names;
  std::vector<std::int32_t> residue_numbers;
};

}  // namespace tsg
