// tsg vr: a scene in a headset through OpenXR (docs/vr.md).
#include <cstdio>
#include <memory>
#include <stdexcept>

#include "app/jobs.h"
#include "app/output.h"
#include "core/error.h"
#include "xr/vr_run.h"

namespace tsg {
namespace {

nlohmann::json to_json(const Percentiles& p) {
  return {{"mean", p.mean}, {"p99", p.p99}, {"max", p.max}, {"count", p.count}};
}

}  // namespace

void add_vr_command(CLI::App& app) {
  struct Opts {
    std::string scene, json;
    VrOptions vr;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* cmd = app.add_subcommand("vr",
                                     "Run a scene in a VR headset through OpenXR (docs/vr.md)");
  cmd->add_option("scene", o->scene, "Scene file (TOML, see docs/scenes.md)")->required();
  cmd->add_option("--backend", o->vr.backend, "Backend instead of the scene's");
  cmd->add_option("--hands", o->vr.hands,
                  "What drives the particle hands: openxr (hand tracking, else the controllers), "
                  "controllers, recording:FILE or procedural:push|pinch|sweep")
      ->capture_default_str();
  cmd->add_option(
      "--haptic-device", o->vr.haptic_device,
      "The glove the hands' feedback also goes to: a serial port, log:FILE.csv, or sim");
  cmd->add_option("--scale", o->vr.scale,
                  "fit (the scene 1 m long), hands (the scene's [hands] mapping) or a "
                  "magnification, room metres per real metre (4e5: 2.4 um appears 0.96 m)")
      ->capture_default_str();
  cmd->add_option("--cycles-per-frame", o->vr.cycles_per_frame,
                  "Cycles per hands frame (default: the scene's [hands] cycles_per_frame)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--frames", o->vr.frames, "Stop after this many frames")
      ->check(CLI::PositiveNumber);
  cmd->add_flag("--mirror", o->vr.mirror, "Show the left eye in a desktop window");
  cmd->add_option("--screenshot", o->vr.screenshot,
                  "PNG of the last frame's two eyes side by side (the scene, without the panel)");
  cmd->add_flag("!--no-depth", o->vr.depth, "Submit no depth layer");
  add_json_option(cmd, o->json, "the frame times, cycles, latencies and events");
  cmd->callback([o] {
    if (!o->vr.screenshot.empty() && !o->vr.frames)
      throw std::runtime_error("--screenshot needs --frames (the picture is of the last frame)");
    const Scene scene = load_scene(o->scene, terminal_progress());
    const VrReport r = run_vr(
        scene, o->vr, [](const std::string& line) { std::fprintf(stderr, "%s\n", line.c_str()); });
    std::fprintf(stderr,
                 "%llu frames (%llu drawn, %llu not to be drawn), frame %.2f ms mean, %.2f ms "
                 "p99; %.1f cycles per frame; hands moved %.1f ms after their tracking sample\n",
                 (unsigned long long)r.frames, (unsigned long long)r.frames_rendered,
                 (unsigned long long)r.frames_not_rendered, r.frame_ms.mean, r.frame_ms.p99,
                 r.cycles_per_frame, r.hands_latency_ms.mean);
    write_json(o->json, {{"scene", o->scene},
                         {"runtime", r.runtime},
                         {"base_space", r.base_space},
                         {"hands", r.hands},
                         {"extensions", r.extensions},
                         {"profiles", r.profiles},
                         {"eye_size", {r.eye_width, r.eye_height}},
                         {"display_rate_hz", r.display_rate_hz},
                         {"frames", r.frames},
                         {"frames_rendered", r.frames_rendered},
                         {"frames_not_rendered", r.frames_not_rendered},
                         {"frames_with_new_state", r.frames_with_new_state},
                         {"frame_ms", to_json(r.frame_ms)},
                         {"render_ms", to_json(r.render_ms)},
                         {"cycles", r.cycles},
                         {"batches", r.batches},
                         {"cycles_per_frame", r.cycles_per_frame},
                         {"simulated_s", r.simulated_s},
                         {"hands_latency_ms", to_json(r.hands_latency_ms)},
                         {"haptic_latency_ms", to_json(r.haptic_latency_ms)},
                         {"vibrations", r.vibrations},
                         {"glove_commands", r.glove_commands},
                         {"held", r.held},
                         {"sessions", r.sessions},
                         {"sessions_lost", r.sessions_lost},
                         {"events", r.events},
                         {"paused", r.paused},
                         {"failure", r.failure}});
    if (!r.failure.empty()) throw NumericalError(r.failure, 0, 0);
  });
}

}  // namespace tsg
