// The desktop viewer: a GLFW window with an OpenGL 4.1 core context, the renderer, the ImGui
// panel and overlay, driven by a ViewSession. With `frames` it stops by itself (scripted use,
// tests), replaying `events` at their frames.
#pragma once

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "view/events.h"
#include "view/panel.h"
#include "view/view_session.h"

namespace tsg {

// No display, or one without OpenGL 4.1 core: the message says which and what to do instead.
struct DisplayError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct ViewerOptions {
  ViewSettings settings;
  std::optional<std::uint64_t> frames;  // stop after this many frames (empty: when closed)
  std::string screenshot;               // PNG of the last frame (the scene, without the panel)
  std::vector<InputEvent> events;       // replayed at their frames
  int width = 1280, height = 720;
};

struct ViewerResult {
  std::uint64_t frames = 0;
  // With `frames`: the last frame's snapshot, its cycle, camera and framebuffer size.
  std::uint64_t cycle = 0;
  NodeState state;
  Camera camera;
  int width = 0, height = 0;
  Panel::Layout panel;  // where the panel was and how its content scrolled
  std::optional<std::pair<std::uint32_t, Vec3d>> grabbed;  // and what was grabbed
  double seconds = 0;                                      // wall time of the frame loop
};

// Throws DisplayError (no display, OpenGL too old), or what the simulation throws.
ViewerResult run_viewer(const Scene& scene, const ViewerOptions& options);

}  // namespace tsg
