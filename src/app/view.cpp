// tsg view (the desktop viewer) and tsg render (the same pictures without a window).
#include <cstdio>
#include <filesystem>
#include <memory>
#include <regex>
#include <stdexcept>

#include "app/jobs.h"
#include "app/output.h"
#include "scene/scene.h"
#include "view/render.h"
#include "view/viewer.h"

namespace tsg {
namespace {

void add_common(CLI::App* cmd, ViewSettings& s, std::string& size) {
  cmd->add_option("--backend", s.backend, "Backend instead of the scene's");
  cmd->add_option("--cycles-per-frame", s.cycles_per_frame,
                  "Simulation cycles per frame (with --hands: default the scene's [hands] "
                  "cycles_per_frame)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--size", size, "Picture size WIDTHxHEIGHT")->capture_default_str();
  cmd->add_option("--hands", s.hands,
                  "Particle hands: a recording, procedural:push|pinch|sweep, or mouse "
                  "(docs/haptics.md)");
  cmd->add_option("--haptic-device", s.haptic_device,
                  "Where the hands' feedback goes: a serial port, log:FILE.csv, or sim");
}

// "AZIMUTH,ELEVATION[,DISTANCE|fit]" in degrees and the scene's length unit, or "fit".
RenderCamera parse_camera(const std::string& text) {
  RenderCamera c;
  if (text == "fit") return c;
  std::smatch m;
  const std::string n = R"(([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?))";
  if (!std::regex_match(
          text, m,
          std::regex(
              std::string(n).append(",").append(n).append("(?:,(?:").append(n).append("|fit))?"))))
    throw std::runtime_error("--camera " + text +
                             ": expected AZIMUTH,ELEVATION[,DISTANCE] (degrees; the distance in "
                             "the scene's length unit, or fit), or fit; e.g. 30,20 or 0,90,400");
  c.azimuth_deg = std::stod(m[1]);
  c.elevation_deg = std::stod(m[2]);
  if (c.elevation_deg < -89 || c.elevation_deg > 89)
    throw std::runtime_error("--camera " + text + ": the elevation must be within -89 ... 89");
  if (m[3].matched) {
    c.distance = std::stod(m[3]);
    if (!(*c.distance > 0))
      throw std::runtime_error("--camera " + text + ": the distance must be > 0");
  }
  return c;
}

// "#RRGGBB", "RRGGBB", or black, white, grey, dark (the viewer's).
Rgb parse_background(const std::string& text) {
  if (text == "dark") return background_colour;
  if (text == "black") return {0, 0, 0};
  if (text == "white") return {1, 1, 1};
  if (text == "grey" || text == "gray") return {0.5f, 0.5f, 0.5f};
  std::smatch m;
  if (!std::regex_match(text, m, std::regex(R"(#?([0-9a-fA-F]{6}))")))
    throw std::runtime_error("--background " + text +
                             ": expected #RRGGBB (hex) or black, white, grey, dark");
  const unsigned v = unsigned(std::stoul(m[1], nullptr, 16));
  return {float((v >> 16) & 255) / 255, float((v >> 8) & 255) / 255, float(v & 255) / 255};
}

// With hands and without --cycles-per-frame, the scene's [hands] cycles_per_frame (the pace the
// hands were recorded for, as in tsg vr and tsg serve).
void take_scene_pace(const CLI::App* cmd, ViewSettings& s, const Scene& scene) {
  if (!s.hands.empty() && cmd->count("--cycles-per-frame") == 0)
    s.cycles_per_frame = scene.hands.cycles_per_frame;
}

}  // namespace

void add_view_commands(CLI::App& app) {
  struct ViewOpts {
    std::string scene, size = "1280x720", events;
    ViewerOptions viewer;
  };
  auto v = std::make_shared<ViewOpts>();
  v->viewer.settings.out_dir = "out/view";
  CLI::App* view = app.add_subcommand("view",
                                      "Open a scene in the interactive viewer (docs/viewer.md)");
  view->add_option("scene", v->scene, "Scene file (TOML, see docs/scenes.md)")->required();
  add_common(view, v->viewer.settings, v->size);
  view->add_option("--frames", v->viewer.frames, "Close after this many frames");
  view->add_option("--screenshot", v->viewer.screenshot, "PNG of the last frame (with --frames)");
  view->add_option("--events", v->events, "Replay input events from this file (docs/viewer.md)");
  add_out_option(view, v->viewer.settings.out_dir, "screenshots and recordings");
  view->callback([v, view] {
    const Scene scene = load_scene(v->scene, terminal_progress());
    take_scene_pace(view, v->viewer.settings, scene);
    parse_size(v->size, v->viewer.width, v->viewer.height);
    if (!v->viewer.screenshot.empty() && !v->viewer.frames)
      throw std::runtime_error("--screenshot needs --frames (the picture is of the last frame)");
    if (!v->events.empty()) v->viewer.events = read_events(v->events);
    const ViewerResult r = run_viewer(scene, v->viewer);
    std::printf("%llu frame%s, %llu cycles in %.2f s (%.1f frames/s)%s%s\n",
                (unsigned long long)r.frames, r.frames == 1 ? "" : "s", (unsigned long long)r.cycle,
                r.seconds, r.seconds > 0 ? double(r.frames) / r.seconds : 0.0,
                v->viewer.screenshot.empty() ? "" : "; screenshot ", v->viewer.screenshot.c_str());
  });

  struct RenderOpts {
    std::string scene, size = "1280x720", colour = "object", out = "out/render", video;
    std::string camera = "fit", background = "dark";
    bool no_video = false, no_overlay = false;
    RenderOptions render;
  };
  auto r = std::make_shared<RenderOpts>();
  CLI::App* render = app.add_subcommand(
      "render", "Render a scene to PNG pictures without a window or display (EGL)");
  render->add_option("scene", r->scene, "Scene file (TOML, see docs/scenes.md)")->required();
  add_out_option(render, r->out,
                 "the pictures, SCENE.png (numbered SCENE_0001.png ... when several)");
  render
      ->add_option("--frames", r->render.frames,
                   "Frames to run, each --cycles-per-frame cycles (0: a picture of the start)")
      ->capture_default_str();
  render->add_option("--every", r->render.every,
                     "A picture every K frames, numbered (default: one of the last frame)");
  add_common(render, r->render.settings, r->size);
  render->add_flag("--structure", r->render.structure, "Show anchors and springs");
  render->add_option("--colour", r->colour, "Colour by object, strain, speed or b-factor")
      ->capture_default_str()
      ->check(CLI::IsMember({"object", "strain", "speed", "b-factor"}));
  render
      ->add_option("--camera", r->camera,
                   "AZIMUTH,ELEVATION[,DISTANCE|fit] in degrees (the distance in the scene's "
                   "length unit; fit: as close as everything allows), or fit: the reset "
                   "view's direction")
      ->capture_default_str();
  render->add_option("--background", r->background, "#RRGGBB, or black, white, grey, dark")
      ->capture_default_str();
  render->add_flag("--no-overlay", r->no_overlay,
                   "Only the scene: no time, scale bar, colour legend, clamp or load marks");
  render
      ->add_option("--video", r->video,
                   "The video of several pictures (default: SCENE.mp4 in --out); needs ffmpeg")
      ->excludes(render->add_flag("--no-video", r->no_video, "No video of several pictures"));
  render->add_option("--fps", r->render.video_fps, "Frames per second of the video")
      ->capture_default_str()
      ->check(CLI::Range(1.0, 240.0));
  render->callback([r, render] {
    const Scene scene = load_scene(r->scene, terminal_progress());
    take_scene_pace(render, r->render.settings, scene);
    parse_size(r->size, r->render.width, r->render.height);
    r->render.camera = parse_camera(r->camera);
    r->render.background = parse_background(r->background);
    r->render.overlay = !r->no_overlay;
    const std::string name = std::filesystem::path(r->scene).stem().string() + ".png";
    r->render.out = output_file(r->out, name).string();
    if (!r->no_video)
      r->render.video =
          r->video.empty()
              ? output_file(r->out, std::filesystem::path(name).stem().string() + ".mp4").string()
              : r->video;
    for (ColourBy c : {ColourBy::object, ColourBy::strain, ColourBy::speed, ColourBy::b_factor})
      if (r->colour == (c == ColourBy::b_factor ? "b-factor" : to_string(c))) r->render.colour = c;
    const RenderResult out = render_scene(scene, r->render);
    std::printf(
        "%zu picture%s: %s%s (%llu frame%s, %llu cycles in %.2f s; drawing %.2f s, "
        "simulating %.2f s; %s)\n",
        out.pictures.size(), out.pictures.size() == 1 ? "" : "s", out.pictures.front().c_str(),
        out.pictures.size() > 1 ? " ..." : "", (unsigned long long)out.frames,
        out.frames == 1 ? "" : "s", (unsigned long long)out.cycles, out.wall_s, out.draw_s,
        out.simulate_s, out.gl.c_str());
    if (!out.video.empty()) std::printf("video: %s\n", out.video.c_str());
    if (!out.video_message.empty())
      std::fprintf(stderr, "tsg render: %s\n", out.video_message.c_str());
  });
}

}  // namespace tsg
