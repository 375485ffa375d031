// A scene's topology for the files other tools read (io/topology.h, docs/outputs.md): every
// node's element, name, residue and chain, the length and time scales, the box.
#pragma once

#include "io/topology.h"
#include "scene/scene.h"

namespace tsg {

// Particles are element C named P, anchors the dummy element X named A, in a residue named
// after the object's type (TEN tensegrity, SPR spring compound, ...) numbered by object, chain
// A, B, ... by object; a molecule's particles keep their atoms' (coarse grains: CG in GRN,
// numbered by grain). The box holds the nodes at cycle 0 with a margin of a tenth of its
// largest side (at least one length unit) around them.
Topology scene_topology(const Scene& scene);

}  // namespace tsg
