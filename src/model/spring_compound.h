// The thesis's baseline (sections 2.6, 4.1.1): a spring compound joins every particle to every
// particle within a radius; no anchors. Its rigidity comes from the particles' formation alone.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "core/parameters.h"
#include "core/system.h"
#include "model/object.h"

namespace tsg {

// Particle centres of a chain (size {n,1,1}), sheet ({nx,ny,1}) or 3-D lattice ({nx,ny,nz}),
// `spacing` apart, in the object's own frame (chain along x, from the origin).
std::vector<Vec3d> lattice_points(std::array<std::uint32_t, 3> size, double spacing);

// Joins every pair of `points` closer than `cutoff` (rest = their distance, constant k at both
// ends). Throws ParameterError for no points, cutoff or k not > 0.
ObjectNodes add_spring_compound(System& system, const std::vector<Vec3d>& points, double cutoff,
                                double k, double particle_radius, std::uint32_t object_id);

// A lattice compound as a scene describes it (docs/scenes.md).
struct SpringCompoundParams {
  Size3 size{10, 1, 1};
  double spacing = 1;     // between lattice points, diameters
  double cutoff = 0;      // springs to every point closer than this; 0: 1.5 x spacing
  double k_spring = 0.1;  // at both ends
  double radius = 0.5;
};
template <>
const ParameterTable<SpringCompoundParams>& parameters<SpringCompoundParams>();

}  // namespace tsg
