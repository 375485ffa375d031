// Restart files: what a stopped run needs to go on where it stopped (docs/scenes.md,
// "Stopping and resuming"): the scene file, the cycle, every node's position and velocity in
// double (exact for the float backends' values), and how far each output file had got. Written
// atomically; read back with every part checked.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/system.h"

namespace tsg {

struct CheckpointOutput {
  std::string file;
  std::uint64_t bytes = 0, frames = 0;  // its length at the cycle; trajectory frames in it
};

struct Checkpoint {
  std::string scene;          // the scene file the run read
  std::uint64_t cycle = 0;    // cycles done
  std::uint64_t springs = 0;  // of the scene's system (with the node count, a check)
  NodeState state;            // every node
  std::vector<CheckpointOutput> outputs;
};

void write_checkpoint(const std::string& path, const Checkpoint& c);
// Throws ParameterError naming the file and what is wrong with it (not a restart file, cut
// short, another version).
Checkpoint read_checkpoint(const std::string& path);

}  // namespace tsg
