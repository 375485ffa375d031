#include "view/render.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <stdexcept>

#include "view/annotations.h"
#include "view/headless.h"
#include "view/picture_overlay.h"
#include "view/renderer.h"
#include "view/video.h"

namespace tsg {
namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// The camera of the options, on the start's drawn spheres.
Camera aim(const ViewSession& session, const RenderOptions& o) {
  const DrawList list = session.draw_list();
  std::vector<Vec3d> centres;
  std::vector<double> radii;
  for (const auto& s : list.spheres) {
    centres.push_back({s[0], s[1], s[2]});
    radii.push_back(s[3]);
  }
  constexpr double degree = 3.141592653589793 / 180;
  Camera c = fit_spheres(centres, radii, o.camera.azimuth_deg * degree,
                         o.camera.elevation_deg * degree, double(o.width) / o.height);
  if (o.camera.distance) c.distance = *o.camera.distance;
  return c;
}

}  // namespace

std::string picture_path(const std::string& out, std::uint64_t index, std::uint64_t count) {
  if (count == 1) return out;
  const std::filesystem::path p(out);
  char number[32];
  std::snprintf(number, sizeof number, "_%04llu", (unsigned long long)index);
  return (p.parent_path() / (p.stem().string() + number + p.extension().string())).string();
}

RenderResult render_scene(const Scene& scene, const RenderOptions& options) {
  if (options.out.empty()) throw std::runtime_error("render: no output file (--out FILE.png)");
  const std::uint64_t every = options.every ? options.every
                                            : std::max<std::uint64_t>(options.frames, 1);
  const std::uint64_t count = options.frames ? options.frames / every : 1;
  if (count == 0)
    throw std::runtime_error("render: --every " + std::to_string(every) +
                             " is more than --frames " + std::to_string(options.frames) +
                             ": no picture would be made");
  HeadlessContext context(options.width, options.height);
  Renderer renderer;
  renderer.background = options.background;
  std::optional<PictureOverlay> overlay;
  if (options.overlay) overlay.emplace(options.width, options.height);
  const OverlayStyle style = overlay_style(options.background);
  FrameClock clock(frame_rate_hz(scene, options.settings));  // the same pictures every time
  ViewSession session(scene, options.settings, clock);
  session.structure = options.structure;
  session.colour = options.colour;
  session.camera = aim(session, options);

  RenderResult r;
  r.gl = gl_description();
  r.camera = session.camera;
  const auto t0 = std::chrono::steady_clock::now();
  // Frame f shows the state after f batches; each batch runs while the frame before it is drawn.
  session.begin_frame();  // the start
  for (std::uint64_t f = 0; f <= options.frames; ++f) {
    if (f > 0) {
      session.begin_frame();  // the batch of frame f
      if (!session.failure.empty()) throw std::runtime_error(session.failure);
    }
    if (f < options.frames) {
      clock.next();
      session.end_frame();
    }
    if (options.frames && (f == 0 || f % every != 0)) continue;
    const auto d0 = std::chrono::steady_clock::now();
    renderer.draw(session.draw_list(), view_matrix(session.camera),
                  projection_matrix(session.camera, double(options.width) / options.height),
                  options.width, options.height);
    if (overlay) {
      ImDrawList& d = overlay->begin();
      draw_caption(d, session, style);
      draw_scale_bar(d, session, options.width, options.height, style);
      const float e = ImGui::GetFontSize();
      draw_legend(d, legend(session.scene(), session.state(), session.colour),
                  float(options.width) - 1.5f * e, float(options.height) - 1.5f * e, style);
      draw_mechanics(d, session, options.width, options.height, style);  // on top
      overlay->end();
    }
    context.finish();
    r.draw_s += seconds_since(d0);
    r.pictures.push_back(picture_path(options.out, r.pictures.size() + 1, count));
    write_png(r.pictures.back(), context.read());
  }
  r.frames = options.frames;
  r.cycles = session.cycle();
  r.wall_s = seconds_since(t0);
  r.simulate_s = session.simulation_seconds();
  if (!options.video.empty() && count > 1) {
    const std::filesystem::path p(options.out);
    const std::string pattern = (p.parent_path() / (p.stem().string() + "_%04d.png")).string();
    const VideoResult v = make_video(pattern, count, options.video, options.video_fps,
                                     options.ffmpeg);
    r.video = v.file;
    r.video_message = v.message;
  }
  return r;
}

}  // namespace tsg
