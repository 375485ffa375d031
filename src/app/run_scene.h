// A scene run to its end with its outputs (session/run_to_end.h), with a progress line on a
// terminal, Ctrl-C and a JSON summary: `tsg run`, also used by `tsg demo`.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "scene/scene.h"

namespace tsg {

struct RunSettings {
  std::string backend;                  // empty: the scene's
  std::optional<std::uint64_t> cycles;  // empty: the scene's
  std::string out_dir;                  // outputs go here (empty: the current folder)
  bool progress = true;                 // a progress line when stderr is a terminal
};

struct SceneResult {
  nlohmann::json summary;  // nodes, particles, anchors, springs, cycles, wall_s, ...
  NodeState final_state;
};

SceneResult run_scene(const Scene& scene, const RunSettings& settings);

// The summary in sentences, on stdout.
void print_summary(const nlohmann::json& summary);

}  // namespace tsg
