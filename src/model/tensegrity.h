// The Tensegrity representation filament (thesis section 4.4, docs/model.md): a chain of
// particles cut into sections, flanked by anchor sets of four anchors that hold it stiff.
#pragma once

#include <cstdint>
#include <string_view>
#include <vector>

#include "core/parameters.h"
#include "core/system.h"
#include "model/centre_line.h"
#include "model/object.h"

namespace tsg {

struct TensegrityParams {
  double k_pp = 0.1;  // particle - particle (the chain)
  double k_aa = 0.1;  // anchor - anchor (in a set, and the bridges)
  double k_ap = 0.1;  // felt by a particle from an anchor
  double k_pa = 0;    // felt by an anchor from a particle; 0: 1 / (particles its set joins), Eq. 17
  double anchor_distance = 2.0;  // anchor to the centre of its set, diameters
  std::uint32_t n_sections = 10;
  std::uint32_t section_length = 10;  // particles per section
  std::uint32_t bridge = 1;           // b: each anchor joined to its match b sets further on
  double particle_radius = 0.5;
  // Not in the thesis: joins each anchor to the two neighbouring corners of the next set
  // (constant k_aa, X-bracing), which gives the filament first-order torsional stiffness. Without
  // it every anchor set can spin freely about the axis (docs/model.md, zero modes).
  bool twist_brace = false;
  // The other reading of the thesis's Fig. 18: each anchor bridged to all four anchors of the
  // set b further on (16 links per pair of sets instead of 4).
  bool bridge_all_corners = false;
};

template <>
const ParameterTable<TensegrityParams>& parameters<TensegrityParams>();

// The most nodes one filament may have (node indices are 32-bit, with room for the rest).
inline constexpr std::uint64_t max_filament_nodes = std::uint64_t(1) << 30;

// Throws ParameterError naming the parameter (outside its table's range, bridge not below
// n_sections, more than max_filament_nodes nodes).
void validate(const TensegrityParams& p);

// The spring-end roles that take the value of the table's spring constant `key`: k_pp the
// chain, k_aa the sets, bridges and braces, k_ap the anchor-to-particle ends; none for others.
std::vector<SpringRole> spring_roles(std::string_view key);

// The filament as the overdamped dynamics takes it: unless k_pa > 0 is given, one k_pa for every
// set, the inner sets' Eq. 17 value 1 / (2 section_length). With it the forces have an energy
// (docs/model.md).
inline TensegrityParams overdamped_params(TensegrityParams p) {
  if (!(p.k_pa > 0)) p.k_pa = 0.5 / double(p.section_length);
  return p;
}

// The springs a filament has, by role: a function of the parameters alone.
struct TensegrityCounts {
  std::uint32_t particles, anchors;
  std::uint32_t particle_springs;  // consecutive particles
  std::uint32_t anchor_particle;   // each set to every particle of its neighbouring sections
  std::uint32_t anchor_anchor;     // the 4 sides and 2 diagonals of every set
  std::uint32_t bridges;           // 4 (n_sections + 1 - bridge), x 4 with bridge_all_corners
  std::uint32_t braces;            // 8 n_sections with twist_brace, else none
  std::uint32_t springs() const {
    return particle_springs + anchor_particle + anchor_anchor + bridges + braces;
  }
};
TensegrityCounts tensegrity_counts(const TensegrityParams& p);

// Length of the filament from the first to the last particle centre: n_sections
// section_length - 1 diameters.
double tensegrity_length(const TensegrityParams& p);

// The drag of a rigid rod of this length and diameter per unit viscosity (a length: gamma =
// viscosity x this), averaged over the directions of motion: 3 pi L / (ln p + nu), p = L / d,
// nu = 0.312 + 0.565/p - 0.100/p^2 (Tirado & Garcia de la Torre 1979, J. Chem. Phys. 71:2581;
// valid for p from 2 to 30 and the slender-body limit beyond). The overdamped dynamics gives
// each particle of a filament an equal share of it (docs/model.md).
double rod_drag_length(double length, double diameter);

// Builds the filament along `line` (particle i at arc length i), every spring at its built
// length, so the object starts in equilibrium in its built shape. Throws ParameterError when a
// path is shorter than the filament.
ObjectNodes add_tensegrity(System& system, const TensegrityParams& p, const CentreLine& line,
                           std::uint32_t object_id);

}  // namespace tsg
