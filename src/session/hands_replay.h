// A scene touched by tracked hands to the recording's end, frame by frame at the recording's
// frame rate (a FrameClock: the same frames every time, as fast as the machine runs them): the
// body of `tsg haptics replay`, also run by the demo.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "session/hands_run.h"

namespace tsg {

struct SiteFeedbackPeak {
  int frequency = 0, amplitude = 0, pressure = 0;
};

struct ReplayedHand {
  std::size_t particles = 0;
  std::array<SiteFeedbackPeak, haptic_site_count> peak{};  // per haptic site, over the frames
};

struct HandsReplay {
  std::uint64_t frames = 0, cycles = 0;
  double tracking_s = 0;
  std::array<std::optional<ReplayedHand>, 2> hands;  // left, right
  std::uint64_t commands_sent = 0, commands_dropped = 0;
  double latency_mean_s = 0, latency_max_s = 0, simulate_mean_s = 0;
  std::vector<std::string> events;  // tracking and grab events, device loss, in order
};

// max_frames 0: the whole recording. `on_frame` (may be empty) sees each frame and the events
// it raised, as they happen.
HandsReplay replay_hands(
    const Scene& scene, TrackingSource& source, std::unique_ptr<Backend> backend,
    HapticDevice* device, std::uint64_t max_frames,
    const std::function<void(const HandsFrame&, const std::vector<std::string>&)>& on_frame);

// The replay's summary (docs/haptics.md): what `tsg haptics replay --json` writes and Python's
// tensegrity.replay_hands returns. `scene_file` and `recording` name the inputs; `device` may be
// null (none).
nlohmann::json summary_json(const HandsReplay& r, const Scene& scene, const std::string& scene_file,
                            const std::string& recording, const std::string& backend,
                            const HapticDevice* device);

}  // namespace tsg
