// The desktop's panel (view/panel.h: the same controls, EI live, the stability warning) in the
// headset: Dear ImGui drawn into the texture of a quad layer that floats above the left
// controller (or stands in the room, to the scene's left, without one); the right controller's
// aim ray points at it and its trigger clicks.
#pragma once

#include <array>
#include <optional>

#include "core/pose.h"
#include "view/panel.h"

struct ImGuiContext;

namespace tsg {

struct Quad {
  Pose pose;  // its centre; the texture's +x along the pose's x, its top along +y
  double width_m = 0, height_m = 0;
};

// Where the ray from `aim` along its -z meets the quad, in pixels of a width x height texture
// (x to the right, y down from the top-left corner); nothing when it misses or points away.
std::optional<std::array<double, 2>> quad_pixel(const Quad& quad, const Pose& aim, int width,
                                                int height);
// 15 cm above the left grip, upright and turned as the grip is about the vertical; without a
// left controller, fixed at (-0.45, 1.4, -0.5) facing the user.
Quad panel_quad(const std::optional<Pose>& left_grip, double width_m, double height_m);

class VrPanel {
 public:
  static constexpr int width_px = 360, height_px = 580;
  static constexpr double width_m = 0.24, height_m = width_m * height_px / width_px;

  VrPanel();  // an ImGui context and its OpenGL 3 renderer (needs a current context)
  ~VrPanel();
  VrPanel(const VrPanel&) = delete;
  VrPanel& operator=(const VrPanel&) = delete;

  // The right controller's aim this frame: whether it points at the panel (its trigger then
  // belongs to the panel, not to the pointer hand).
  bool point(const Quad& quad, const std::optional<Pose>& aim, bool pressed);
  // Draws the panel for the idle session into `texture` (the quad swapchain's image).
  void draw(ViewSession& session, unsigned texture, double frame_s);

 private:
  ImGuiContext* context_ = nullptr;
  Panel panel_;
  unsigned framebuffer_ = 0;
  std::optional<std::array<double, 2>> mouse_;
  bool pressed_ = false;
};

}  // namespace tsg
