// A scene replayed with tracked hands to its recording's end (session/hands_replay.h), with
// the source and device opened by name, events and progress on stderr, and a JSON summary:
// `tsg haptics replay`, also used by `tsg demo`.
#pragma once

#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>

#include "scene/scene.h"

namespace tsg {

// recording: a file or procedural:NAME; device: a serial port, log:FILE, sim or empty (none);
// backend empty: the scene's; max_frames 0: the whole recording. Prints tracking and grab
// events as they happen (on stderr) and returns the summary (docs/haptics.md).
nlohmann::json replay_hands(const Scene& scene, const std::string& scene_file,
                            const std::string& recording, const std::string& device,
                            const std::string& backend, std::uint64_t max_frames);
// The summary in sentences, on stdout.
void print_replay_summary(const nlohmann::json& summary);

}  // namespace tsg
