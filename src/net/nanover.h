// NanoVer's messages for our simulations (docs/network.md; the protocol of
// IRL2/nanover-server-py at 46938c92, 2026-08-07): frames built from our state in NanoVer's
// units, interactions (a user's pull on particles) turned into our traps, and the conversions
// between our simulation units and NanoVer's nm, ps and kJ/mol.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/system.h"
#include "core/units.h"
#include "net/msgpack.h"
#include "scene/scene.h"

namespace tsg {

// kJ/mol in joules, and NanoVer's force and spring constant units in SI.
inline constexpr double avogadro = 6.02214076e23;
inline constexpr double kj_per_mol_j = 1e3 / avogadro;                  // 1.66e-21 J
inline constexpr double kj_per_mol_nm_n = kj_per_mol_j / 1e-9;          // 1.66e-12 N
inline constexpr double kj_per_mol_nm2_n_per_m = kj_per_mol_j / 1e-18;  // 1.66e-3 N/m

struct NanoverUnits {
  explicit NanoverUnits(const Units& units);
  double nm_per_length;             // one simulation length in nm
  double ps_per_cycle;              // one cycle in ps (the thesis's 44.44 ns for the microtubule)
  double force_per_kj_mol_nm;       // simulation force units in 1 kJ/(mol nm)
  double stiffness_per_kj_mol_nm2;  // simulation stiffness units in 1 kJ/(mol nm^2)
};

// What a frame shows: the particles in node order (anchors are the filaments' invisible
// structure), and the springs between two particles as bonds.
struct FrameTopology {
  std::vector<std::uint32_t> nodes;  // frame index -> node
  std::vector<std::int64_t> index;   // node -> frame index, -1 for anchors
  std::vector<std::uint32_t> bonds;  // pairs of frame indices
};
FrameTopology frame_topology(const System& system);

// The first frame (frame.index 0: everything a client needs) and a later one (positions and
// time only), as NanoVer's frame maps: typed arrays as little-endian binary.
msgpack::Map full_frame(const Scene& scene, const FrameTopology& topology, const NodeState& state,
                        const NanoverUnits& units, std::uint64_t cycle);
msgpack::Map positions_frame(const FrameTopology& topology, const NodeState& state,
                             const NanoverUnits& units, std::uint64_t cycle, std::uint64_t index);

// A user's interaction (state key interaction.<id>).
struct Interaction {
  Vec3d position_nm{};
  std::vector<std::uint32_t> particles;  // frame indices
  std::string type = "gaussian";         // gaussian, spring or constant
  double scale = 1;
  double max_force = 1e300;  // kJ/(mol nm) per particle; NanoVer's default is unbounded
  std::string owner;         // owner.id
};
// Throws std::invalid_argument naming the field that is missing or wrong (a particle index past
// the frame's count, a non-finite position, an unknown type).
Interaction parse_interaction(const msgpack::Value& value, std::size_t particle_count);

// NanoVer's pull (imd/imd_force.py), per particle of the interaction: towards `position` from
// the particles' centre, d = centre - position, F = scale f(d) / N with f = -k d (spring, k =
// 2 kJ/(mol nm^2)), -d exp(-|d|^2 / 2) (gaussian, sigma 1 nm) or -d / |d| (constant), each
// particle's force at most max_force. As our traps, F_i = k_i (target_i - x_i): the target is the
// particle moved by -d and k_i the pull's stiffness along d, at most `stiffness_cap` (simulation
// units; what the update keeps stable). Refreshed every tick, so a trap holds the pull as it
// was at the tick's start.
struct TrapPull {
  std::uint32_t node;
  Vec3d target;
  double stiffness;
};
std::vector<TrapPull> interaction_traps(const Interaction& interaction,
                                        const FrameTopology& topology, const NodeState& state,
                                        const NanoverUnits& units, double stiffness_cap);

}  // namespace tsg
