// What the renderer draws for a state: one sphere per particle (anchors too when the structure
// is shown) with its radius and colour, and a line per spring when the structure is shown.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <utility>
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

// The strain that is full red: strain 0 is blue, half of it white.
inline constexpr double full_strain = 0.05;

// One colour per node. Strain: mean |length - rest| / rest of the node's springs over
// full_strain (so that no strain is blue, not white: it stands out from the springs' lines);
// speed: |v| over the largest speed of the state; B-factor: over the object's range, nodes
// without one grey.
std::vector<Rgb> node_colours(const Scene& scene, const NodeState& state, ColourBy by);

// What the colours of a mode mean, for the overlay of the window and the pictures: a colour bar
// (low to high, labelled at its ends and middle), or named swatches (objects).
struct Legend {
  std::string title;
  std::vector<Rgb> ramp;                   // empty: swatches
  std::array<std::string, 3> ramp_labels;  // low, middle, high
  std::vector<std::pair<Rgb, std::string>> swatches;
  std::size_t more = 0;  // not listed (objects, or with many, names)
};
Legend legend(const Scene& scene, const NodeState& state, ColourBy by);

inline constexpr Rgb spring_colour{0.75f, 0.75f, 0.45f};

struct DrawList {
  std::vector<std::array<float, 4>> spheres;  // x, y, z, radius
  std::vector<Rgb> sphere_colours;
  std::vector<std::array<float, 3>> line_ends;  // two per line
  std::vector<Rgb> line_colours;                // one per end
};

constexpr double anchor_draw_radius = 0.15;  // anchors have no size; drawn small, in grey

// Each spring's strain |length - rest| / rest (0 for a spring of rest length 0).
std::vector<double> spring_strains(const System& system, const NodeState& state);

// Particles always; anchors (grey, anchor_draw_radius) and springs only with `structure`, the
// springs in spring_colour or, given their strains, coloured as the strain mode colours nodes.
DrawList make_draw_list(const System& system, const NodeState& state,
                        const std::vector<Rgb>& colours, bool structure,
                        const std::vector<double>& strains = {});

}  // namespace tsg
