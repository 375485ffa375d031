// Trajectories as extended XYZ: one frame per block, "N", a comment line with the frame's
// properties, then one line per node "type x y z radius object". VMD (molfile xyz plugin,
// built in) and OVITO (extended XYZ) open it as it is. Type P = particle, A = anchor;
// lengths in particle diameters (diameter_m in the comment line gives one in metres).
#pragma once

#include <cstdint>
#include <string>

#include "core/system.h"
#include "io/atomic_file.h"

namespace tsg {

class XyzTrajectory {
 public:
  // `diameter_m`: one length unit in metres, written in every frame's comment line so that a
  // reader can convert positions to SI.
  XyzTrajectory(const std::string& path, double diameter_m) : out_(path), diameter_m_(diameter_m) {}
  // Goes on with a committed trajectory of `frames` frames in its first `keep` bytes.
  XyzTrajectory(const std::string& path, double diameter_m, std::uint64_t keep,
                std::uint64_t frames)
      : out_(path, keep), diameter_m_(diameter_m), frames_(frames) {}
  // Nodes' kinds, radii and objects from `system`, positions from `state`.
  void frame(const System& system, const NodeState& state, std::uint64_t cycle, double time_s);
  void commit() { out_.commit(); }
  void close() { out_.close(); }      // AtomicOutput::close
  void publish() { out_.publish(); }  // the frames so far under the name; writing goes on
  std::uint64_t size() const { return out_.size(); }
  std::uint64_t frames() const { return frames_; }
  const std::string& path() const { return out_.path(); }

 private:
  AtomicOutput out_;
  double diameter_m_;
  std::uint64_t frames_ = 0;
};

}  // namespace tsg
