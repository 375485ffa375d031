// What a simulation is made of: nodes (particles and anchors) as one array per quantity, and the
// springs between them. Built by the model layer, validated here, loaded by a backend.
#pragma once

#include <cstdint>
#include <vector>

#include "core/units.h"
#include "core/vec3.h"

namespace tsg {

enum class NodeKind : std::uint8_t {
  particle,  // visible, collides
  anchor,    // invisible, never collides, still moves
};

// Which object parameter a spring end's constant comes from, so a live change of one parameter
// (e.g. k_aa of one object) rewrites exactly the entries of that role.
enum class SpringRole : std::uint8_t {
  generic,
  particle_particle,  // k_pp
  anchor_anchor,      // k_aa
  anchor_particle,    // k_ap: felt by the particle from an anchor
  particle_anchor,    // k_pa: felt by the anchor from a particle
  bridge,             // anchor to anchor of another anchor set
  brace,              // anchor to a neighbouring corner of the next set (torsional bracing)
  joint,              // to a joint anchor shared by two objects
};

const char* to_string(SpringRole role);

// One spring between nodes a and b. Each end feels its own constant (the thesis's k_ap / k_pa).
struct Spring {
  std::uint32_t a = 0, b = 0;
  double rest = 0;
  double k_a = 0, k_b = 0;
  SpringRole role_a = SpringRole::generic, role_b = SpringRole::generic;
};

struct Nodes {
  std::vector<Vec3d> position;
  std::vector<Vec3d> velocity;
  std::vector<double> radius;
  std::vector<NodeKind> kind;
  // 1: kinematic. A fixed node feels no force; each cycle it moves by its own velocity, which
  // only Simulation::move_fixed changes (zero for a clamped end, the tracked motion for a hand).
  std::vector<std::uint8_t> fixed;
  std::vector<std::uint32_t> object;
  // Contact strength factor: a contact between i and j has strength
  // collision_strength * max(contact_scale[i], contact_scale[j]) (hands touch harder).
  std::vector<double> contact_scale;
  // Drag per unit viscosity, in diameters (the overdamped dynamics: drag coefficient
  // gamma_i = viscosity x drag_length_i x diameter). A particle starts with Stokes's 6 pi r, an
  // anchor with 0 (it follows its springs quasi-statically); the filament builder gives every
  // particle its share of the slender rod's drag (docs/model.md).
  std::vector<double> drag_length;

  std::size_t size() const { return position.size(); }
  // Appends a node at rest and returns its index.
  std::uint32_t add(NodeKind k, Vec3d x, double r, std::uint32_t object_id = 0,
                    bool is_fixed = false);
};

struct System {
  Nodes nodes;
  std::vector<Spring> springs;
  Units units;  // what one length, mass and cycle are in SI (the overdamped dynamics needs it)

  std::uint32_t add_spring(std::uint32_t a, std::uint32_t b, double k,
                           SpringRole role = SpringRole::generic);  // rest = current distance
  std::size_t particle_count() const;
};

// Throws ParameterError naming the first invalid node or spring (negative or non-finite radius,
// non-finite position or velocity, negative or non-finite contact scale or drag, spring to itself
// or out of range, negative rest length, non-finite constant, arrays of different lengths).
void validate(const System& system);

// Positions and velocities: what a backend hands back.
struct NodeState {
  std::vector<Vec3d> position;
  std::vector<Vec3d> velocity;
};

}  // namespace tsg
