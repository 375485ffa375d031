// What the renderer draws for a state: one sphere per particle (anchors too when the structure
// is shown) with its radius and colour, and a line per spring when the structure is shown.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "core/system.h"
#include "scene/scene.h"

namespace tsg {

enum class ColourBy { object, strain, speed, b_factor };
const char* to_string(ColourBy c);
ColourBy next(ColourBy c);

using Rgb = std::array<float, 3>;

// A colour map from 0 (blue) through white to 1 (red); values outside are clamped.
Rgb diverging(double t);

// One colour per node. Strain: mean |length - rest| / rest of the node's springs, mapped so that
// 5 % is full red; speed: |v| over the largest speed of the state; B-factor: over the object's
// range, nodes without one grey.
std::vector<Rgb> node_colours(const Scene& scene, const NodeState& state, ColourBy by);

struct DrawList {
  std::vector<std::array<float, 4>> spheres;  // x, y, z, radius
  std::vector<Rgb> sphere_colours;
  std::vector<std::array<float, 3>> line_ends;  // two per spring
};

constexpr double anchor_draw_radius = 0.15;  // anchors have no size; drawn small, in grey

// Particles always; anchors (grey, anchor_draw_radius) and springs only with `structure`.
DrawList make_draw_list(const System& system, const NodeState& state,
                        const std::vector<Rgb>& colours, bool structure);

}  // namespace tsg
