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

// "WxH" -> width, height.
void parse_size(const std::string& text, int& width, int& height) {
  std::smatch m;
  if (!std::regex_match(text, m, std::regex(R"((\d{1,5})x(\d{1,5}))")))
    throw std::runtime_error("--size " + text + ": expected WIDTHxHEIGHT, e.g. 1280x720");
  width = std::stoi(m[1]), height = std::stoi(m[2]);
  if (width < 1 || height < 1)
    throw std::runtime_error("--size " + text + ": must be at least 1x1");
}

void add_common(CLI::App* cmd, ViewSettings& s, std::string& size) {
  cmd->add_option("--backend", s.backend, "Backend instead of the scene's");
  cmd->add_option("--cycles-per-frame", s.cycles_per_frame, "Simulation cycles per frame")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--size", size, "Picture size WIDTHxHEIGHT")->capture_default_str();
  cmd->add_option("--hands", s.hands,
                  "Particle hands: a recording, procedural:push|pinch|sweep, or mouse "
                  "(docs/haptics.md)");
  cmd->add_option("--haptic-device", s.haptic_device,
                  "Where the hands' feedback goes: a serial port, log:FILE.csv, or sim");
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
  view->callback([v] {
    const Scene scene = load_scene(v->scene, terminal_progress());
    parse_size(v->size, v->viewer.width, v->viewer.height);
    if (!v->viewer.screenshot.empty() && !v->viewer.frames)
      throw std::runtime_error("--screenshot needs --frames (the picture is of the last frame)");
    if (!v->events.empty()) v->viewer.events = read_events(v->events);
    const ViewerResult r = run_viewer(scene, v->viewer);
    std::printf("%llu frames, %llu cycles in %.2f s (%.1f frames/s)%s%s\n",
                (unsigned long long)r.frames, (unsigned long long)r.cycle, r.seconds,
                r.seconds > 0 ? double(r.frames) / r.seconds : 0.0,
                v->viewer.screenshot.empty() ? "" : "; screenshot ", v->viewer.screenshot.c_str());
  });

  struct RenderOpts {
    std::string scene, size = "1280x720", colour = "object", out = "out/render", video;
    bool no_video = false;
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
      ->add_option("--video", r->video,
                   "The video of several pictures (default: SCENE.mp4 in --out); needs ffmpeg")
      ->excludes(render->add_flag("--no-video", r->no_video, "No video of several pictures"));
  render->add_option("--fps", r->render.video_fps, "Frames per second of the video")
      ->capture_default_str()
      ->check(CLI::Range(1.0, 240.0));
  render->callback([r] {
    const Scene scene = load_scene(r->scene, terminal_progress());
    parse_size(r->size, r->render.width, r->render.height);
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
        "%zu picture%s: %s%s (%llu frames, %llu cycles in %.2f s; drawing %.2f s, "
        "simulating %.2f s; %s)\n",
        out.pictures.size(), out.pictures.size() == 1 ? "" : "s", out.pictures.front().c_str(),
        out.pictures.size() > 1 ? " ..." : "", (unsigned long long)out.frames,
        (unsigned long long)out.cycles, out.wall_s, out.draw_s, out.simulate_s, out.gl.c_str());
    if (!out.video.empty()) std::printf("video: %s\n", out.video.c_str());
    if (!out.video_message.empty())
      std::fprintf(stderr, "tsg render: %s\n", out.video_message.c_str());
  });
}

}  // namespace tsg
