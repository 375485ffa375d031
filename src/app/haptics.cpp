// tsg haptics replay | generate: a scene touched by recorded or procedural hands, driving the
// glove (or a log, or a simulated stick); and the procedural recordings.
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <memory>
#include <string>
#include <unistd.h>

#include "app/jobs.h"
#include "app/output.h"
#include "app/replay_hands.h"
#include "core/error.h"
#include "interact/procedural_hand.h"
#include "io/atomic_file.h"
#include "session/hands_replay.h"
#include "session/scene_backend.h"

namespace tsg {
namespace {

void add_replay(CLI::App& parent) {
  struct Options {
    std::string recording, scene, device, backend, json;
    std::uint64_t frames = 0;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = parent.add_subcommand(
      "replay", "Run a scene touched by recorded hands, headless, and drive a haptic device");
  cmd->add_option("recording", opt->recording,
                  "Hand recording (docs/haptics.md), or procedural:push|pinch|sweep")
      ->required();
  cmd->add_option(
         "scene", opt->scene,
         "Scene file; its [hands] and [haptics] tables, or their defaults (docs/haptics.md)")
      ->required();
  cmd->add_option("--device", opt->device,
                  "Serial port of the glove's stick (/dev/ttyUSB0), log:FILE.csv, or sim");
  cmd->add_option("--backend", opt->backend, "Backend instead of the scene's");
  cmd->add_option("--frames", opt->frames, "Stop after this many frames (default: the recording)");
  add_json_option(cmd, opt->json, "a summary");
  cmd->callback([opt] {
    const nlohmann::json summary = replay_hands(load_scene(opt->scene, terminal_progress()),
                                                opt->scene, opt->recording, opt->device,
                                                opt->backend, opt->frames);
    print_replay_summary(summary);
    write_json(opt->json, summary);
  });
}

void add_generate(CLI::App& parent) {
  struct Options {
    std::string gesture, out = "out/haptics";
    double rate = 30;
    bool both = false;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = parent.add_subcommand("generate",
                                        "Write a hand recording of a procedural gesture");
  cmd->add_option("gesture", opt->gesture, "push, pinch or sweep")->required();
  add_out_option(cmd, opt->out, "the recording, GESTURE.hands (GESTURE_both.hands with --both)");
  cmd->add_option("--rate", opt->rate, "Frames per second")->capture_default_str();
  cmd->add_flag("--both", opt->both, "Both hands (the left mirrored beside the right)");
  cmd->callback([opt] {
    ProceduralSource source(gesture_script(opt->gesture), Hand::right, opt->both);
    const std::vector<RecordedFrame> frames = record(source, opt->rate);
    const std::string file =
        output_file(opt->out, opt->gesture + (opt->both ? "_both" : "") + ".hands").string();
    write_recording(file, frames);
    std::printf("Wrote %s: %zu frames of %s over %.1f s.\n", file.c_str(), frames.size(),
                opt->gesture.c_str(), source.duration_s());
  });
}

}  // namespace

nlohmann::json replay_hands(const Scene& scene, const std::string& scene_file,
                            const std::string& recording, const std::string& device_spec,
                            const std::string& backend_name, std::uint64_t max_frames) {
  const std::unique_ptr<TrackingSource> source = open_tracking_source(recording);
  const std::unique_ptr<HapticDevice> device = open_haptic_device(device_spec);
  const std::string backend = backend_name.empty() ? scene.backend : backend_name;
  const bool terminal = ::isatty(2);
  const HandsReplay r = replay_hands(
      scene, *source, scene_backend(scene, backend)(), device.get(), max_frames,
      [terminal](const HandsFrame& f, const std::vector<std::string>& events) {
        for (const std::string& e : events)
          std::fprintf(stderr, "%s%s\n", terminal ? "\r\033[K" : "", e.c_str());
        if (terminal && f.frame % 30 == 0)
          std::fprintf(stderr, "\r\033[Kframe %llu, %.2f s of tracking",
                       (unsigned long long)f.frame, f.time_s);
      });
  if (terminal) std::fprintf(stderr, "\r\033[K");
  return summary_json(r, scene, scene_file, recording, backend, device.get());
}

void print_replay_summary(const nlohmann::json& s) {
  std::printf("Replayed %s on %s: %llu frames (%.2f s of tracking), %llu cycles.\n",
              s["recording"].get<std::string>().c_str(), s["scene"].get<std::string>().c_str(),
              s["frames"].get<unsigned long long>(), s["tracking_s"].get<double>(),
              s["cycles"].get<unsigned long long>());
  for (auto& [side, h] : s["hands"].items()) {
    std::printf("%s hand, %zu particles; peak feedback (frequency/amplitude/pressure):",
                side.c_str(), h["particles"].get<std::size_t>());
    for (auto& [site, p] : h["peak_feedback"].items())
      std::printf(" %s %d/%d/%d", site.c_str(), p["frequency"].get<int>(),
                  p["amplitude"].get<int>(), p["pressure"].get<int>());
    std::printf("\n");
  }
  const double frame_budget = 1.0 / s["frame_rate_hz"].get<double>();
  const double latency_max = s["latency_max_s"].get<double>();
  std::printf(
      "Latency from tracking sample to the last haptic command: mean %.2f ms, max %.2f ms "
      "(a frame is %.2f ms)%s.\n",
      s["latency_mean_s"].get<double>() * 1e3, latency_max * 1e3, frame_budget * 1e3,
      latency_max <= frame_budget ? "" : "; slower than real time");
  if (s["device"] != "none")
    std::printf("Device %s: %llu commands sent, %llu dropped. %s\n",
                s["device"].get<std::string>().c_str(),
                s["commands_sent"].get<unsigned long long>(),
                s["commands_dropped"].get<unsigned long long>(),
                s["device_summary"].get<std::string>().c_str());
}

void add_haptics_command(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("haptics", "Hands and haptic feedback without the hardware");
  cmd->require_subcommand(1);
  add_replay(*cmd);
  add_generate(*cmd);
}

}  // namespace tsg
