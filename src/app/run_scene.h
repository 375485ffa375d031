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
  std::string checkpoint;               // restart file (in out_dir); empty: none
  std::uint64_t checkpoint_every = 0;   // also every this many cycles
  std::string resume;                   // restart file to go on from; empty: from the start
};

struct SceneResult {
  nlohmann::json summary;  // nodes, particles, anchors, springs, cycles, wall_s, ...
  NodeState final_state;
  int stopped_by = 0;  // the signal that stopped it (SIGINT, SIGTERM, SIGHUP); 0: it ended
};

// Ctrl-C, SIGTERM and SIGHUP stop the run between chunks: the outputs keep what was written and
// the restart file (settings.checkpoint) the state; the summary says where it stopped.
SceneResult run_scene(const Scene& scene, const RunSettings& settings);

// The summary in sentences, on stdout.
void print_summary(const nlohmann::json& summary);

}  // namespace tsg
