// tsg render: the viewer's renderer without a window (EGL, no X server): a scene run for a
// number of frames, a picture every K frames (numbered when there are several), and a video of
// them through ffmpeg (view/video.h).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "view/renderer.h"
#include "view/view_session.h"

namespace tsg {

// Where the camera looks from: azimuth about the vertical (y) and elevation above the x-z plane,
// towards the centre of the scene; at a distance in the scene's length unit, or (empty) as close
// as it can be with everything in the picture (fit_spheres).
struct RenderCamera {
  double azimuth_deg = reset_yaw * 180 / 3.141592653589793;
  double elevation_deg = reset_pitch * 180 / 3.141592653589793;
  std::optional<double> distance;
};

struct RenderOptions {
  ViewSettings settings;
  std::string out;  // FILE.png; several pictures: FILE_0001.png, FILE_0002.png, ...
  // Frames run: frame f shows the state after f * cycles_per_frame cycles, so N frames run
  // exactly N * cycles_per_frame cycles; 0: one picture of the start.
  std::uint64_t frames = 1;
  std::uint64_t every = 0;  // a picture of every K-th frame: frames K, 2K, ...; 0: the last
  int width = 1280, height = 720;
  bool structure = false;  // anchors and springs
  ColourBy colour = ColourBy::object;
  RenderCamera camera;
  Rgb background = background_colour;
  // Drawn over the scene: the time, the scale bar, the colour legend, and the clamps and loads
  // (view/annotations.h).
  bool overlay = true;
  std::string video;  // FILE.mp4 of the pictures (with several); empty: none
  double video_fps = 30;
  std::string ffmpeg;  // the program (empty: ffmpeg on the PATH or in /usr/bin)
};

struct RenderResult {
  std::vector<std::string> pictures;
  std::string video;          // empty: none made
  std::string video_message;  // why not, when one was asked for
  std::string gl;             // the OpenGL implementation
  Camera camera;              // the pictures'

  std::uint64_t frames = 0, cycles = 0;
  double wall_s = 0;      // the frame loop
  double simulate_s = 0;  // worker thread, running cycles (overlaps drawing)
  double draw_s = 0;      // main thread: draw list, rendering, until the GPU finished
};

// Throws std::runtime_error (no EGL, bad size or options) or what the simulation throws.
RenderResult render_scene(const Scene& scene, const RenderOptions& options);

// The path of picture `index` (1-based) of `count`: `out` itself when there is one.
std::string picture_path(const std::string& out, std::uint64_t index, std::uint64_t count);

}  // namespace tsg
