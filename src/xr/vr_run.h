// `tsg vr`: a scene in a headset through OpenXR (docs/vr.md). The scene runs on the session
// layer's worker (LiveRun with particle hands) with the predicted display time as its clock;
// each frame draws the last finished snapshot for both eyes and never waits for the
// simulation; the cycles per batch adapt so that simulating plus rendering fit the display
// period. A lost session is recreated when the runtime is back; a headset that is not there
// yet is waited for.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "scene/scene.h"

namespace tsg {

struct VrOptions {
  std::string backend;           // empty: the scene's
  std::string hands = "openxr";  // openxr | controllers | recording:FILE | procedural:NAME
  std::string haptic_device;     // the glove: a serial port, log:FILE, sim; empty: none
  // "fit" (the scene's bounding box 1 m long), "hands" (the scene's [hands] mapping: recorded
  // hands reach the same places), or a magnification (room metres per real metre).
  std::string scale = "fit";
  std::optional<std::uint64_t> frames;            // stop after this many frames (empty: until exit)
  std::optional<std::uint64_t> cycles_per_frame;  // empty: the scene's hands table's
  bool mirror = false;                            // show the left eye in a desktop window
  std::string screenshot;          // PNG of the last frame's two eyes side by side (needs frames)
  bool depth = true;               // submit depth where the runtime takes it
  double retry_s = 0.5;            // between tries when the headset or runtime is away
  std::string out_dir = "out/vr";  // recordings started from the panel
};

struct Percentiles {
  double mean = 0, p99 = 0, max = 0;
  std::size_t count = 0;
};

struct VrReport {
  std::string runtime, base_space, hands;  // hands: what drove them
  std::vector<std::string> extensions, profiles;
  int eye_width = 0, eye_height = 0;
  double display_rate_hz = 0;
  std::uint64_t frames = 0, frames_rendered = 0, frames_not_rendered = 0;
  std::uint64_t frames_with_new_state = 0;  // a batch had finished: a fresh snapshot drawn
  std::uint64_t cycles = 0, batches = 0, sessions = 0, sessions_lost = 0;
  std::uint64_t vibrations = 0;  // xrApplyHapticFeedback calls
  std::uint64_t glove_commands = 0;
  Percentiles frame_ms;          // from one xrWaitFrame's return to the next
  Percentiles render_ms;         // both eyes drawn (glFinish included)
  Percentiles hands_latency_ms;  // tracking sample -> the batch that moved the hand particles ended
  Percentiles haptic_latency_ms;    // tracking sample -> the haptic command sent for its batch
  double cycles_per_frame = 0;      // mean
  double simulated_s = 0;           // clock time the scene ran (the scene's pace)
  std::vector<std::size_t> held;    // per hand (left, right): the most particles held at once
  std::vector<std::string> events;  // session, tracking and grab events, in order
  std::string failure;              // a numerical failure of the simulation (it then pauses)
  bool paused = false;              // at the end (the panel's pause)
};

// Throws DisplayError (no X display or OpenGL 4.1), OpenXrUnavailable (no runtime: the message
// says what to do), ParameterError (bad options). `say` gets progress and events as they happen.
VrReport run_vr(const Scene& scene, const VrOptions& options,
                const std::function<void(const std::string&)>& say);

}  // namespace tsg
