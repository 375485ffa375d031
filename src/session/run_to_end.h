// A scene run headless to a cycle with its outputs (docs/scenes.md): trajectory frames and
// observable rows at their cycles, written atomically, in chunks sized to about a tenth of a
// second of the clock so that the caller can show progress and stop it. The body of `tsg run`
// and the demo's runs.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "core/simulation.h"
#include "scene/scene.h"
#include "session/clock.h"

namespace tsg {

struct RunProgress {
  std::uint64_t cycle = 0, cycles = 0;  // done, to do in all
  double elapsed_s = 0;                 // clock time since the start
};

struct EndResult {
  std::string backend;
  RunReport total;
  double wall_s = 0;                    // clock time of the run
  std::string trajectory, observables;  // the files written (empty: none)
  std::uint64_t trajectory_frames = 0;
  NodeState final_state;
};

// Runs `cycles` cycles. `progress` (may be empty) is called after each chunk; when it returns
// false the run stops and throws std::runtime_error, the outputs' temporary files removed.
// out_dir (created; empty: the current folder) holds outputs given by relative paths.
EndResult run_to_end(const Scene& scene, std::unique_ptr<Backend> backend, std::uint64_t cycles,
                     const std::string& out_dir, const Clock& clock,
                     const std::function<bool(const RunProgress&)>& progress);

}  // namespace tsg
