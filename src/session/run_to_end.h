// A scene run headless to a cycle with its outputs (docs/scenes.md): trajectory frames and
// observable rows at their cycles, written atomically, in chunks sized to about a tenth of a
// second of the clock so that the caller can show progress and stop it. The body of `tsg run`
// and the demo's runs.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/simulation.h"
#include "io/checkpoint.h"
#include "scene/scene.h"
#include "session/clock.h"

namespace tsg {

struct RunProgress {
  std::uint64_t cycle = 0, cycles = 0;  // done, to do in all
  double elapsed_s = 0;                 // clock time since the start
};

// Restart files (io/checkpoint.h): where to write one, how often, and one to go on from.
struct Checkpointing {
  std::string file;         // the restart file (relative: in the output folder); empty: none
  std::uint64_t every = 0;  // also every this many cycles, with the outputs so far; 0: never
  const Checkpoint* resume = nullptr;  // go on from this one (its outputs continued)
};

struct EndResult {
  std::string backend;
  RunReport total;
  double wall_s = 0;                    // clock time of the run
  std::string trajectory, observables;  // the files written (empty: none)
  std::vector<std::string> topology;    // beside the trajectory: its PSF (and PDB)
  std::uint64_t trajectory_frames = 0;
  NodeState final_state;
  bool stopped = false;    // the caller stopped it (outputs so far written, and the restart file)
  std::string checkpoint;  // the restart file written last (empty: none)
};

// Runs to cycle `cycles`. `progress` (may be empty) is called after each chunk; when it returns
// false the run stops there: the outputs hold what was written up to that cycle (whole frames
// and rows), the restart file (if one is named) the state, and the result says `stopped`.
// A run that ends writes the restart file too. A resumed run starts at its checkpoint's cycle,
// appending to the outputs as they were then. out_dir (created; empty: the current folder) holds
// outputs and the restart file given by relative paths. Throws ParameterError when the
// checkpoint is not of this scene or is past `cycles`.
EndResult run_to_end(const Scene& scene, std::unique_ptr<Backend> backend, std::uint64_t cycles,
                     const std::string& out_dir, const Clock& clock,
                     const std::function<bool(const RunProgress&)>& progress,
                     const Checkpointing& checkpointing = {});

}  // namespace tsg
