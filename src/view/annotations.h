// What the overlay draws over the scene, in the window and in tsg render's pictures alike (ImGui
// draw lists, sized in units of the font's height): the scale bar (a round SI length at the
// depth of the camera's target), the legend of the colour mode, and the mechanics of the scene:
// each clamp (an object's fixed nodes) as a hatched wall across the object, each object's loads
// as one arrow on the loaded particles with their total force in SI, and the straight line a
// clamped object started on, dashed, so that its bend shows.
#pragma once

#include "view/appearance.h"
#include "view/view_session.h"

struct ImDrawList;

namespace tsg {

struct OverlayStyle {
  Rgb text{1, 1, 1};
  Rgb box{0, 0, 0};  // behind the labels, the scale bar and the legend
  float box_alpha = 0.47f;
  Rgb clamp{0.67f, 0.69f, 0.73f}, load{1.0f, 0.59f, 0.16f};
};

// Light marks on a dark background, dark ones on a light background.
OverlayStyle overlay_style(const Rgb& background);

// Top left: the cycle and, when the scene's units have one, the simulated time (pictures).
void draw_caption(ImDrawList& d, const ViewSession& s, const OverlayStyle& style);
// Bottom left.
void draw_scale_bar(ImDrawList& d, const ViewSession& s, int width, int height,
                    const OverlayStyle& style);
// Its bottom-right corner at (right, bottom), pixels.
void draw_legend(ImDrawList& d, const Legend& legend, float right, float bottom,
                 const OverlayStyle& style);
void draw_mechanics(ImDrawList& d, const ViewSession& s, int width, int height,
                    const OverlayStyle& style);

}  // namespace tsg
